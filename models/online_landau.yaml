# lidar_completion model manifest: read before the weights are loaded
format_version: 1
network:
  architecture: seeded
  encoder1_hidden: 32
  encoder1_out: 64
  encoder2_hidden: 128
  global_features: 256
  coarse_points: 1920
  coarse_hidden: 256
  grid_size: 1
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
weights_sha256: 6537ac968d70f32b8c2ed3b7ff1c71ad7e6e3c07edba406776600dc470154b19
libtorch_version: 1.13.0
training:
  loss:
    name: landau
    params:
      offset: mode
    terms:
      low_band: weight 1, band 0.1, two-sided
  dataset: data/cars_splice_ufo_tr
  split: train
  steps: 4000
  init_model: runs/s37/seeds2048_swa_ufo_seed1/model.pt (GP's stage 1, docs/results/s37/seeds2048_continued/; weights sha256 c22eba3418c5bf38)
  init_steps: 24000
  seed: 1
  batch_size: 16
  world_size: 1
  matmul_dtype: float32
metrics:
  averaged_snapshots: 39
  seconds_per_step: 0.29590104100000003
  val_cd_l1_x1e3_best: 14.717584460883884
  val_cd_l1_x1e3_final: 14.717584460883884
