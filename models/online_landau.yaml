# lidar_completion model manifest: read before the weights are loaded
format_version: 1
network:
  architecture: online
  encoder1_hidden: 32
  encoder1_out: 64
  encoder2_hidden: 128
  global_features: 256
  coarse_points: 128
  coarse_hidden: 512
  grid_size: 4
  grid_scale: 0.050000000000000003
  fold_hidden: 128
  max_input_points: 2048
  output_points: 2048
frame: pcn_canonical
weights_file: online_landau.pt
weights_sha256: 9a2854ec134446a35677228b55ff5c25df4057b3f96e441f9ee00cc19e39aa23
libtorch_version: 1.13.0
training:
  loss:
    name: landau
    params:
      offset: mode
  dataset: data/cars
  split: train
  steps: 1000
  seed: 1
metrics:
  seconds_per_step: 0.63155863000000001
  val_cd_l1_x1e3_best: 19.792832180456749
  val_cd_l1_x1e3_final: 20.452379424651134
