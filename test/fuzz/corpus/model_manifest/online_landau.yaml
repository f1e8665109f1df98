# lidar_completion model manifest: read before the weights are loaded
format_version: 1
network:
  architecture: seeded
  encoder1_hidden: 32
  encoder1_out: 64
  encoder2_hidden: 128
  global_features: 256
  coarse_points: 64
  coarse_hidden: 512
  grid_size: 4
  fold_hidden: 128
  max_input_points: 2048
  input_seeds: 32
  grid_scale: 0.050000000000000003
  mirror_seeds: true
  output_points: 2048
frame: pcn_canonical
weights_file: online_landau.pt
weights_sha256: 211ae632d517d16431559f00bf459b14f03fac53eb070439fddc022eb6b9f1d3
libtorch_version: 1.13.0
training:
  loss:
    name: landau
    params:
      offset: mode
  dataset: data/cars_aug
  split: train
  steps: 20000
  seed: 1
metrics:
  seconds_per_step: 0.14140609200000001
  val_cd_l1_x1e3_best: 16.943033947378204
  val_cd_l1_x1e3_final: 16.943033947378204
