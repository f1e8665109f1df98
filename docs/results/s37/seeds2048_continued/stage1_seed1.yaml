# Session 37, rule GP (docs/results/s37/seeds2048_continued/rule.md), stage 1 of 2, seed 1: G's run
# (docs/results/s37/seeds2048/seeds2048_seed1.yaml) continued from its step-20,000 checkpoint as
# session 28 continued the shipped lineage (docs/results/s28/seeds512_splice_landau_visible_mirrorenc_swa_ufo_seed1.yaml):
# 4,000 steps at 1e-4 with 40 snapshots averaged, on the 38 source cars of data/cars_splice_ufo.
dataset: data/cars_splice_ufo
out_dir: runs/s37/seeds2048_swa_ufo_seed1
# G: 2,048 seeds of one point (the baseline: 512 of a 2 x 2 grid); the coarse layer half as wide
# (256), so that the coarse head's 1,920 x 3 outputs keep the model under the issue's 10 MB.
network: {architecture: seeded, coarse_points: 1920, coarse_hidden: 256, input_seeds: 64, grid_size: 1,
          grid_scale: 0.015, mirror_encoder: true}
loss: {name: landau}
composition: pcn        # coarse + alpha * fine, PCN's alpha schedule
batch_size: 16
steps: 24000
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
average_from_step: 20000
average_every: 100
average_learning_rate: 1.0e-4
