# The canonical side (session 25, issue "Completion quality"): the shipped recipe
# (seeds512_splice_landau_visible_mirrorenc.yaml) with network.canonical_side instead of the
# mirror encoder: each input whose points lie mostly at z > 0 is mirrored and its completion
# mirrored back, so the network sees every car from one side at no inference cost (the mirror
# encoder costs 1.2-1.5x on the network). float32 products (this machine's CPU has no bfloat16
# products that accumulate in float).
# Data: lidar_completion dataset --out data/cars_splice --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2 --aug-splice 0.5
dataset: data/cars_splice
out_dir: runs/seeds512_splice_landau_visible_canonside_seed1
network: {architecture: seeded, coarse_points: 384, input_seeds: 64, grid_size: 2, grid_scale: 0.015,
          canonical_side: true}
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
seed: 1
num_threads: 1
training_matmul_dtype: float32
