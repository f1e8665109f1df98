# Completion node (lidar_completion/CompletionNodelet, completion_node). Every key is validated at
# start: a bad value makes the node refuse to start with the reason. max_fidelity, max_mmd,
# compute_mmd, mmd_refresh, mmd_budget_ms, keep_measured_points, point_support, track_accumulation,
# track_accumulation_window_s and withhold_low_quality can also
# be changed while it runs (dynamic_reconfigure, cfg/Completion.cfg; both gate values in [1e-6, 1]).
model_path: ""              # NAME.pt or NAME.ts with NAME.yaml beside it (launch files set the shipped model)
bank_dir: ""                # folder of complete reference clouds for MMD; "" = no MMD
num_threads: 2              # threads for one message (1-64): each inference gets num_threads / parallel_objects (at least 1; libtorch's and OpenBLAS's pools, setComputeThreads), an MMD search running alone all of them
parallel_objects: 2         # objects of one message completed at the same time (1-64); their outputs are published together, in input order
queue_size: 2               # (1-10000) input messages waiting for the worker; newest wins, drops are counted
target_frame: ""            # publish completions in this frame (tf2); "" = the input frame
tf_timeout: 0.1             # seconds to wait for the transform into target_frame (0-10)
min_points: 1               # objects with fewer points are reported (too_few_points), not completed
max_points: 100000          # larger clouds are rejected (too_many_points): a segmentation error, not a car
max_objects_per_message: 256      # objects of one message beyond this are reported (too_many_points, "message limit"), not completed
max_points_per_message: 2000000   # the same for the message's points (>= max_points): bounds one message's memory and time
max_fidelity: 0.005         # quality gate, canonical units: Fidelity above this flags low_quality
max_mmd: 0.01               # quality gate: MMD above this flags low_quality
compute_mmd: true           # the MMD gate against bank_dir for every completed object (ReferenceBank::within: exact yes/no, ~0.5 ms at max_mmd 0.01), and exact MMD values per mmd_refresh
mmd_refresh: budget         # every: the exact MMD of every completion (~6-9 ms per object on 2 threads: 18 cars do not fit a 10 Hz sweep); budget: exact values per track after each message within mmd_budget_ms, oldest first, published with their age (mmd_age); untracked objects (track -1, the `points` input) then get the gate's decision but no value: use every for them; off: the gate only
mmd_budget_ms: 25.0         # (0-1000) mmd_refresh budget: wall time per input message for exact values (stops early when the next message waits)
max_mmd_age: 2.0            # (0-3600 s) /diagnostics counts published objects whose MMD value is older than this, or missing, as stale
point_support: false        # true: every published point carries FLOAT32 fields seen_distance and mirror_distance, metres to the nearest measured point and to the nearest measured point mirrored in the box's plane of symmetry (after `measured` when both are on): grasp or plan only where the scan supports the completion; 1.2 ms per object (p99 3.9 ms, docs/BENCHMARKS.md)
track_accumulation: true    # true (session 30, by its rule: validation drives CD-L1 -1.83, F1 +0.062 at the defaults below): a tracked object (track_id >= 0, with its box: the track crop input) is completed from its track's recent sweeps, held in its box frame, instead of this sweep's points alone; Fidelity, the surface projection, keep_measured_points and point_support then read them too (docs/RESULTS.md, "What a track has seen")
track_accumulation_window_s: 3.0   # (> 0 s of input stamps) older sweeps' points are dropped; a stamp earlier than the track's latest (a bag looped) starts it afresh
track_accumulation_voxel_size: 0.15 # (> 0 m) earlier sweeps' points are kept one per cube of this side (the newest); this sweep's points are all kept. 0.15 and 256 keep every sweep of the 10 Hz replay on 2 cores; 0.05 and 4096 gain a quarter more (CD-L1 -2.26) at 2.9x the inference time and lost 29 of 100 sweeps there (docs/BENCHMARKS.md)
track_accumulation_max_points: 256  # (>= 1) earlier sweeps' points kept per track at most, the oldest dropped first; the network reads at most the model's max_input_points of the total (uniformly subsampled); the cluster path (robot.launch, kitti_replay.launch segmentation:=clusters) keeps 2048, so that a parked car's memory holds both its ends (-0.61 CD-L1 on the test drives, every sweep kept)
track_accumulation_max_size_change: 0.25      # (> 0) the identity check between a track's consecutive boxes, which starts the track afresh when it fails (a tracker's identity switch, a reused id): the box's length, width or height changed by more than this share
track_accumulation_max_heading_change_deg: 45 # (> 0 degrees) ... or its heading turned by more than this (either way; a heading flipped end for end would mirror the memory)
track_accumulation_max_speed_mps: 70          # (> 0 m/s) ... or its centre moved by more than 1 m + this x the time between the boxes (in the boxes' frame: a sensor frame adds the ego's speed)
track_accumulation_max_box_jitter_m: 0.07     # (>= 0 m, 0: off) the jitter gate: a track whose box centre jitters more than this (standard deviation per horizontal axis, from its last 10 boxes' deviations from the line through the two before each) is completed from its sweep alone, until its boxes steady; accumulation helped at 5 cm and 1 degree of jitter and hurt at 10 cm and 2
track_accumulation_max_box_jitter_deg: 1.5    # (>= 0 degrees, 0: off) ... or whose heading jitters more than this
track_accumulation_fixed_frame: ""            # a frame fixed in the world (odom) through TF: a parked track's points are remembered there, where they were measured, instead of in its box frame (for boxes that change from sweep to sweep, the cluster segmenter's: docs/RESULTS.md, "The cluster path's tracker"); "": every track by its boxes
track_accumulation_max_parked_speed_mps: 1.0  # (>= 0 m/s, 0: never parked) with a fixed frame: a track whose box centre moved slower than this over its last boxes (at least 3) is parked; the jitter gate does not hold it back
track_accumulation_parked_only: false         # true: only parked tracks are completed from their memory, the others from their sweep alone (the cluster path: its boxes misplace a moving track's memory)
parked_box_refit: false                       # true (the cluster path's launch files set it): a parked track's box is refitted to what the track has seen (its sweeps remembered in track_accumulation_fixed_frame) by the whole-vehicle fit, for boxes fitted to one sweep's cluster; a tracker's box stands when the refit disagrees (docs/RESULTS.md, "Parked boxes refitted to what the track has seen")
parked_box_refit_max_heading_change_deg: 20   # (0, 90] degrees: the refit is used only within this of the given box's heading (modulo 180; the given box's sense is kept)
parked_box_refit_max_center_shift_m: 1.5      # (> 0 m) ... and with its centre within this of the given box's (xy)
keep_measured_points: false # true: the published cloud is the completion, then the object's measured points, with a FLOAT32 field `measured` (1 measured, 0 network); Fidelity/MMD stay on the completion's points
surface_projection_radius: 0.05 # (0-1, canonical frame: car length 1) the network's points with >= 5 measured points within this radius are projected onto the measured surface (a Gaussian-weighted local plane): test CD-L1 -0.4, F1 +0.03 (docs/RESULTS.md, "Projecting onto the measured surface"), ~1 ms more per object; the 10 Hz replay with ~18 cars a sweep kept every sweep with it in four of five runs on 2 cores, one run lost 2 of 100 (docs/BENCHMARKS.md). 0 = the network's own points, the setting that buys the most time back
surface_projection_mirror: true # the scan mirrored in the box's plane of symmetry counts as measured too (cars are left-right symmetric); false when boxes are fitted to one-sided clusters and may sit off the car's centre
surface_projection_max_points: 4096 # (0, or >= 5) scans with more points are thinned to this many (uniformly, fixed seed) for the projection: the search tree over a close car's 5,000-30,000 points cost more than the projection itself (validation CD-L1 +0.002, not separable); 0 = all
withhold_low_quality: false # true: flagged objects are not published on `completed` (still on completed_objects)
classes: [Car]              # object classes completed (exact names); objects of other classes (the cluster segmenter's Unknown, KITTI's Pedestrian, ...) are skipped and counted (skipped_class, /diagnostics); [] = every class
fit_vehicle_boxes: true     # an object given without a box (the `points` input) gets its whole-vehicle box, the sensor at the origin of its cloud's frame (core/vehicle_box.h); false: the smallest box around its points
