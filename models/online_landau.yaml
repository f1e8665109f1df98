# lidar_completion model manifest: read before the weights are loaded
format_version: 1
network:
  architecture: seeded
  encoder1_hidden: 32
  encoder1_out: 64
  encoder2_hidden: 128
  global_features: 256
  coarse_points: 384
  coarse_hidden: 512
  grid_size: 2
  fold_hidden: 128
  max_input_points: 2048
  input_seeds: 64
  refine_neighbors: 0
  refine_hidden: 64
  grid_scale: 0.014999999999999999
  mirror_seeds: true
  box_input: false
  mirror_encoder: true
  canonical_side: false
  output_points: 2048
frame: pcn_canonical
weights_file: online_landau.pt
weights_sha256: 8030783159d4b36f2f5a8a43e8b4bbf80a6c8b73d7fa162ad253093878a16d74
libtorch_version: 1.13.0
training:
  loss:
    name: landau
    params:
      offset: mode
    terms:
      low_band: weight 0.5, band 0.1, two-sided
  dataset: data/cars_splice_ufo_tr
  split: train
  steps: 4000
  init_model: models/online_landau.pt as shipped in bbf6fd8 (weights sha256 b8da35eb2fcb201d)
  init_steps: 24000
  seed: 1
  batch_size: 16
  world_size: 1
  matmul_dtype: float32
metrics:
  averaged_snapshots: 39
  seconds_per_step: 0.26125494900000001
  val_cd_l1_x1e3_best: 14.825587135512453
  val_cd_l1_x1e3_final: 14.825587135512453
