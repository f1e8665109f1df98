# The reviewed list of car meshes (issue: data). Only cars, vans, pickups and SUVs; colour
# variants of one geometry are listed once (the loader also drops exact geometry duplicates).
# Every mesh keeps its source package and licence in the data set's manifest: point clouds made
# from these meshes carry the mesh's licence.
#
# sources: where a mesh family comes from.
#   package: Debian package; the set-up step downloads it with `apt-get download` into the cache
#            (~/.cache/lidar_completion) and extracts only the listed files, unless the package is
#            installed (then its files are read in place).
#   root:    folder inside the package that `file` paths are relative to.
#   up:      the mesh's up axis (+x|-x|+y|-y|+z|-z); the longer horizontal extent becomes the
#            length (+x of the object frame).
#   scale:   metres per mesh unit.
#   front:   +length | -length: where the vehicle's front is along its length axis in the file
#            (checked on side views against PCN's demo car, whose front is at +x).
sources:
  flightgear:
    package: flightgear-data-base
    licence: GPL-2+
    root: usr/share/games/flightgear/Scenery/Models
    up: +y
    scale: 1.0
    front: -length
  torcs:
    package: torcs-data
    licence: GPL-2+ or Free Art License 1.3
    root: usr/share/games/torcs/cars
    up: +y
    scale: 1.0
    front: +length
  opencity:
    package: opencity-data
    licence: GPL-2+
    root: usr/share/games/opencity/graphism/vehicle
    up: +y
    scale: 8.0   # toy-scale models: a Buick of 0.59 units is 4.7 m long
    front: +length   # low-poly boxes: front and back are hard to tell apart
  # Sweet Home 3D's additional furniture (session 22): its catalogues are zip archives (.sh3f)
  # whose models come in mixed units, so every entry gives its length (the catalogue's `depth`).
  # Opt-in: not in the default data set or MMD bank (`--source all` or the source's name).
  sh3d_scopia:
    package: sweethome3d-furniture
    licence: CC-BY-3.0 (Scopia Visual Interfaces Systems, s.l.)
    root: usr/share/sweethome3d/furniture
    archive: Scopia.sh3f
    up: +y
    front: +length
    opt_in: true
  sh3d_katorlegaz:
    package: sweethome3d-furniture
    licence: CC-BY-3.0-US (Andrew Kator and Jennifer Legaz)
    root: usr/share/sweethome3d/furniture
    archive: KatorLegaz.sh3f
    up: +y
    front: +length
    opt_in: true
  sh3d_blendswap:
    package: sweethome3d-furniture
    licence: CC-BY-3.0 (BlendSwap contributor Ruff)
    root: usr/share/sweethome3d/furniture
    archive: BlendSwap-CC-BY.sh3f
    up: +y
    front: +length
    opt_in: true
  # UFO: Alien Invasion's civilian vehicles (session 28): Quake II MD2 models inside a zip (.pk3),
  # in inconsistent units (a golf of 89 units, a saloon of 170), so every entry gives its length;
  # wheels are a second file for some (`parts`). Low-poly: 113-940 triangles. Opt-in.
  ufoai:
    package: ufoai-data
    licence: GPL-2+ (ufo_van1 GPL-2; the package's debian/copyright)
    root: usr/share/games/ufoai/base
    archive: 0models.pk3
    up: +z
    front: +length
    opt_in: true
  # Trigger Rally's three rally cars (session 33): each `.vehicle` file (XML) names an OBJ body
  # without wheels, its scale to metres and the wheels' positions and radius; the loader builds
  # the car from it (sim/mesh.h). 616-694 body triangles, 3.5-3.75 m long. Inside the package's
  # data.zip. The kitcar, super500 and wrc liveries of a car share one geometry. Opt-in.
  triggerrally:
    package: trigger-rally-data
    licence: GPL-2+
    root: usr/share/games/trigger-rally
    archive: data.zip
    up: +z
    front: +length
    opt_in: true

# Excluded after review: flightgear buses, trucks, fire engines, ambulances and airport vehicles
# longer than 6.6 m (not cars); torcs car1-ow1 (open-wheel racer) and buggy (dune buggy);
# opencity fire and truck (not cars); sweethome3d-furniture's
# buses, trucks, fork lift, scooters and toy car, its Peugeot 308 CC (a convertible with the roof
# down: an open cabin no parked KITTI car shows), Concept Sedan 01 v2 (01 v1 with other wheels)
# and Concept Sedan 02 Sport (02 with another bumper); ufoai-data's military vehicles (hummer,
# jeep, puma, buggy), its crashed cars and trailer, and the golf, transporter, van3 and landy,
# whose width would be 2.1-2.6 m at a car's length (caricature proportions), car2 (a shell
# without an underbody, with a separate interior) and van2 (a pickup whose arches hold no wheels).
#
# split: fixed by mesh, never by view, so test figures are on cars the network never saw
# (train 70%, val 10%, test 20%, each class represented in train and test).
meshes:
  # flightgear: saloons and hatchbacks
  - {id: fg_vw_jetta, source: flightgear, file: Transport/VWJetta_S1.ac, class: car, split: train}
  - {id: fg_vw_passat, source: flightgear, file: Transport/VWPassat_S1.ac, class: car, split: train}
  - {id: fg_bmw3, source: flightgear, file: Transport/bmw3silver.ac, class: car, split: test}
  - {id: fg_camaro, source: flightgear, file: Transport/camaroblack.ac, class: car, split: train}
  - {id: fg_policecar_gr, source: flightgear, file: Transport/gr_policar1.ac, class: car, split: train}
  - {id: fg_hatchback, source: flightgear, file: Transport/hatchback_black.ac, class: car, split: train}
  - {id: fg_hatchback_followme, source: flightgear, file: Airport/Vehicle/hatchback_red_follow_me.ac, class: car, split: val}
  - {id: fg_honda, source: flightgear, file: Transport/honda1.ac, class: car, split: train}
  - {id: fg_policecar_it, source: flightgear, file: Transport/it_policecar1.ac, class: car, split: train}
  - {id: fg_mazda_wagon, source: flightgear, file: Transport/mazda_wagontaxi.ac, class: car, split: test}
  - {id: fg_camry, source: flightgear, file: Transport/tcamryblack.ac, class: car, split: train}
  - {id: fg_golf, source: flightgear, file: Transport/vwgolfsilver.ac, class: car, split: test}
  # flightgear: SUVs
  - {id: fg_honda_crv, source: flightgear, file: Transport/hondacrvblack.ac, class: suv, split: train}
  - {id: fg_hummer_h2, source: flightgear, file: Transport/hummerh2-ba.ac, class: suv, split: train}
  - {id: fg_volvo_xc90, source: flightgear, file: Transport/volvoxc90s1.ac, class: suv, split: test}
  - {id: fg_followme_suv, source: flightgear, file: Airport/Vehicle/EDDI-FollowMe.ac, class: suv, split: train}
  # flightgear: pickups
  - {id: fg_dodge_ram, source: flightgear, file: Transport/dodgeramblue.ac, class: pickup, split: train}
  - {id: fg_pickup_long, source: flightgear, file: Transport/pickupblue.ac, class: pickup, split: test}
  - {id: fg_pickup, source: flightgear, file: Transport/pickupred1.ac, class: pickup, split: train}
  # flightgear: vans
  - {id: fg_minibus, source: flightgear, file: Transport/minibusblue1.ac, class: van, split: train}
  - {id: fg_minibus_b, source: flightgear, file: Transport/minibusgreen1.ac, class: van, split: val}
  - {id: fg_van_muc, source: flightgear, file: Transport/van-blue-muc.ac, class: van, split: train}
  - {id: fg_transit, source: flightgear, file: Transport/vantransitwhite1.ac, class: van, split: train}
  - {id: fg_van_white, source: flightgear, file: Transport/vanwhite.ac, class: van, split: test}
  - {id: fg_van_white_b, source: flightgear, file: Transport/vanwhite1.ac, class: van, split: train}
  - {id: fg_voyager, source: flightgear, file: Transport/voyager1.ac, class: van, split: train}
  - {id: fg_sprinter, source: flightgear, file: Airport/Vehicle/BFD_Sprinter_308.ac, class: van, split: train}
  # torcs: saloons, stock cars and GT cars
  - {id: torcs_alfa155_dtm, source: torcs, file: 155-DTM/155-DTM.acc, class: car, split: train}
  - {id: torcs_acura_nsx, source: torcs, file: acura-nsx-sz/acura-nsx-sz.acc, class: car, split: train}
  - {id: torcs_baja_bug, source: torcs, file: baja-bug/baja-bug.acc, class: car, split: test}
  - {id: torcs_stock1, source: torcs, file: car1-stock1/car1-stock1.acc, class: car, split: train}
  - {id: torcs_stock2, source: torcs, file: car1-stock2/car1-stock2.acc, class: car, split: val}
  - {id: torcs_trb1, source: torcs, file: car1-trb1/car1-trb1.acc, class: car, split: train}
  - {id: torcs_trb3, source: torcs, file: car1-trb3/car1-trb3.acc, class: car, split: train}
  - {id: torcs_car2_trb1, source: torcs, file: car2-trb1/car2-trb1.acc, class: car, split: train}
  - {id: torcs_car3_trb1, source: torcs, file: car3-trb1/car3-trb1.acc, class: car, split: train}
  - {id: torcs_car4_trb1, source: torcs, file: car4-trb1/car4-trb1.acc, class: car, split: test}
  - {id: torcs_car5_trb1, source: torcs, file: car5-trb1/car5-trb1.acc, class: car, split: train}
  - {id: torcs_car6_trb1, source: torcs, file: car6-trb1/car6-trb1.acc, class: car, split: train}
  - {id: torcs_car7_trb1, source: torcs, file: car7-trb1/car7-trb1.acc, class: car, split: train}
  - {id: torcs_car8_trb1, source: torcs, file: car8-trb1/car8-trb1.acc, class: car, split: train}
  - {id: torcs_p406, source: torcs, file: p406/p406.acc, class: car, split: train}
  # opencity: small toy-scale cars (7.7 MB package; what the tests use)
  - {id: oc_buick, source: opencity, file: buickS/buickS.ac, class: car, split: train}
  - {id: oc_clio, source: opencity, file: clior/clior.ac, class: car, split: train}
  - {id: oc_police, source: opencity, file: police/police.ac, class: car, split: val}
  - {id: oc_renault8, source: opencity, file: renault8-sport/renault8-sport.ac, class: car, split: test}
  # sweethome3d-furniture (opt-in, session 22): a second validation family, unseen by every
  # shipped model. Session 22 trained on them first (commit 36d4725: all ten in train) and they
  # did not help on these validation and test cars (docs/RESULTS.md), so they now serve to
  # choose models on 14 validation meshes instead of 4 (`--source all --split val`). The test
  # meshes stay those of sessions 1-21, so the goal figures stay comparable.
  - {id: sh_seat_leon, source: sh3d_scopia, file: scopia/seat_leon/seat_leon.obj, class: car, split: val, length_m: 4.195}
  - {id: sh_renault_scenic, source: sh3d_scopia, file: scopia/renault-scenic/renault-scenic.obj, class: van, split: val, length_m: 4.262}
  - {id: sh_suv, source: sh3d_scopia, file: scopia/suv/suv.obj, class: suv, split: val, length_m: 4.631}
  - {id: sh_chevrolet, source: sh3d_scopia, file: scopia/chevrolet/chevrolet.obj, class: car, split: val, length_m: 4.457}
  - {id: sh_van, source: sh3d_scopia, file: scopia/van/van.obj, class: van, split: val, length_m: 5.958}
  - {id: sh_smart, source: sh3d_scopia, file: scopia/smart-car/smart-car.obj, class: car, split: val, length_m: 2.528}
  - {id: sh_concept_sedan_01, source: sh3d_katorlegaz, file: katorlegaz/concept-sedan-01v1/concept-sedan-01v1.obj, class: car, split: val, length_m: 4.711}
  - {id: sh_concept_sedan_02, source: sh3d_katorlegaz, file: katorlegaz/concept-sedan-02/concept-sedan-02.obj, class: car, split: val, length_m: 4.398}
  - {id: sh_vw_new_beetle, source: sh3d_katorlegaz, file: katorlegaz/VW-new-beetle/VW-new-beetle.obj, class: car, split: val, length_m: 4.091}
  - {id: sh_ford_focus, source: sh3d_blendswap, file: blendswap-cc-by/fordFocus/fordFocus.obj, class: car, split: val, length_m: 4.358}
  # ufoai (opt-in, session 28): lengths chosen so that width and height are a car's; front
  # judged on side views (bonnet, windscreen rake, rear face: docs/results/s28/ufoai_meshes.png)
  - {id: ufo_car3, source: ufoai, file: models/objects/cars/car3/car3.md2, class: car, split: train, length_m: 4.3}
  - {id: ufo_car4, source: ufoai, file: models/objects/cars/car4/car.md2, class: car, split: train, length_m: 4.6}
  - {id: ufo_policecar, source: ufoai, file: models/objects/cars/policecar/policecar.md2, class: car, split: train, length_m: 4.3}
  - {id: ufo_van1, source: ufoai, file: models/objects/cars/van/van1.md2, parts: [models/objects/cars/van/van1t.md2], class: van, split: train, length_m: 4.7}
  - {id: ufo_4x4, source: ufoai, file: models/objects/cars/4x4/4x4.md2, parts: [models/objects/cars/4x4/4x4_t.md2], class: suv, split: train, length_m: 4.3, front: -length}
  - {id: tr_cordo, source: triggerrally, file: vehicles/cordo_kitcar/cordo_kitcar.vehicle, class: car, split: train}
  - {id: tr_evo, source: triggerrally, file: vehicles/evo_kitcar/evo_kitcar.vehicle, class: car, split: train}
  - {id: tr_fox, source: triggerrally, file: vehicles/fox_kitcar/fox_kitcar.vehicle, class: car, split: train}
