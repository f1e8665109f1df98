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
  output_points: 2048
frame: pcn_canonical
weights_file: online_landau.pt
weights_sha256: 951880b37dd7f2134b4603a59b791f9d95277e51ffff7746b61db9b3a96dac11
libtorch_version: 1.13.0
training:
  loss:
    name: landau
    params:
      offset: mode
  dataset: data/cars_splice
  split: train
  steps: 20000
  seed: 2
  batch_size: 16
  world_size: 1
  matmul_dtype: float32
metrics:
  seconds_per_step: 0.54564227100000007
  val_cd_l1_x1e3_best: 15.082717718869837
  val_cd_l1_x1e3_final: 15.1310929023723
