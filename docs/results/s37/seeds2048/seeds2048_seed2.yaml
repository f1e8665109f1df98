# Session 37, candidate G of docs/results/s37/seeds2048/rule.md: the mirror-encoder recipe
# (config/train/seeds512_splice_landau_visible_mirrorenc.yaml, session 25) with 2,048 folding seeds
# of one point each instead of 512 of four; seed 2. Same data, steps, schedule and products.
dataset: data/cars_splice
out_dir: runs/s37/seeds2048_seed2
# G: 2,048 seeds of one point (the baseline: 512 of a 2 x 2 grid); the coarse layer half as wide
# (256), so that the coarse head's 1,920 x 3 outputs keep the model under the issue's 10 MB.
network: {architecture: seeded, coarse_points: 1920, coarse_hidden: 256, input_seeds: 64, grid_size: 1,
          grid_scale: 0.015, mirror_encoder: true}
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
