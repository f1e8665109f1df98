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
  mirror_encoder: false
  canonical_side: false
  output_points: 2048
frame: pcn_canonical
weights_file: online_landau_clusters.pt
weights_sha256: c2fc4f12fb3c96dc44b2a6be083405a745361c1dbc62bcff1a27327046b3fade
libtorch_version: 1.13.0
training:
  loss:
    name: landau
    params:
      offset: mode
  dataset: data/cars_splice_ufo_tr
  split: train
  steps: 4000
  init_model: models/online_landau_clusters.pt as shipped before (weights sha256 69fbbe3e07febef2)
  init_steps: 20000
  seed: 1
  batch_size: 16
  world_size: 1
  matmul_dtype: bfloat16
metrics:
  averaged_snapshots: 39
  seconds_per_step: 0.23442804899999997
  val_cd_l1_x1e3_best: 18.853504228399412
  val_cd_l1_x1e3_final: 18.860979717658218
