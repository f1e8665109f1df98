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
  output_points: 2048
frame: pcn_canonical
weights_file: online_landau_clusters.pt
weights_sha256: 69fbbe3e07febef2b6cebac3c839c29da75185e89ce6679b561264380c7868a1
libtorch_version: 1.13.0
training:
  loss:
    name: landau
    params:
      offset: mode
  dataset: data/cars_splice
  split: train
  steps: 20000
  seed: 1
  batch_size: 16
  world_size: 1
  matmul_dtype: bfloat16
metrics:
  seconds_per_step: 0.076543677000000004
  val_cd_l1_x1e3_best: 18.968446815443656
  val_cd_l1_x1e3_final: 19.075752464359034
