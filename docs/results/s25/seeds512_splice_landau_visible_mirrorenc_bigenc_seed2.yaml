# The encoder twice as wide (session 25, issue "Completion quality"): the mirror-encoder recipe
# (seeds512_splice_landau_visible_mirrorenc.yaml, shipped in session 25) with both PointNet stages
# twice as wide (64-128 and 256-512: a 512-d global feature). Session 24's oracle put the
# remaining error in the encoder; session 5 stopped this width untried at 2,000 steps (cost).
# float32 products (this machine's CPU has no bfloat16 products that accumulate in float).
# Data: lidar_completion dataset --out data/cars_splice --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2 --aug-splice 0.5
dataset: data/cars_splice
out_dir: runs/seeds512_splice_landau_visible_mirrorenc_bigenc_seed2
network: {architecture: seeded, coarse_points: 384, input_seeds: 64, grid_size: 2, grid_scale: 0.015,
          encoder1_hidden: 64, encoder1_out: 128, encoder2_hidden: 256, global_features: 512,
          mirror_encoder: true}
loss: {name: landau}
composition: pcn        # coarse + alpha * fine, PCN's alpha schedule
batch_size: 16
steps: 20000
learning_rate: 1.0e-3
lr_decay: 0.7
lr_decay_every: 2000
complete_surface: visible
gt_points: 4096         # random subset of the 16384-point visible-surface cloud per sample and step
val_every: 1000
val_samples: 128
checkpoint_every: 500
seed: 2
num_threads: 1
training_matmul_dtype: float32
