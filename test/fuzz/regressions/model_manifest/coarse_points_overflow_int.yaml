# lidar_completne dmoiol manifest: read before the weights are loaded
format_version: 1
network:
  architecture: seeded
  encoder1_hidden: 32
  encoder1_out: 64
  encoder2_hidden: 128
  global_features: 256
  coarse_points: 640000003
  mirror_seeds: true
  output_points: 2048
frame: pcn_canonical
weights_file: online_la439fddc022eb6b9f1d3
libtorch_version: 1.13.0
training:
  loss:
    name: landax1e3947378204
