# The mirror encoder (session 24, issue "Completion quality"): the shipped recipe
# (seeds512_splice_landau_visible_bf16.yaml) with the encoder reading the input and its mirror
# image as one cloud (network.mirror_encoder), so its global feature does not depend on which
# side of the car was seen. float32 products: this session's CPU (AVX2, no AVX-512) has no
# bfloat16 products that accumulate in float (docs/BENCHMARKS.md, session 24).
# Data: lidar_completion dataset --out data/cars_splice --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2 --aug-splice 0.5
dataset: data/cars_splice
out_dir: runs/seeds512_splice_landau_visible_mirrorenc_seed2
network: {architecture: seeded, coarse_points: 384, input_seeds: 64, grid_size: 2, grid_scale: 0.015,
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
