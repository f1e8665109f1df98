# Session 36, candidate R of docs/results/s36/band_floor/rule.md: session 33's shipped recipe
# (git show a9b5517:models/online_landau.train.yaml) from the weights it started from, P's band term on the band's lowest third; seed 2.
# The parent: git show bbf6fd8:models/online_landau.{pt,yaml} > runs/s36/parent/ (run.sh does it).
dataset: data/cars_splice_ufo_tr
out_dir: runs/s36/band_r_seed2
init_model: runs/s36/parent/online_landau.pt
network: {architecture: seeded, coarse_points: 384, input_seeds: 64, grid_size: 2, grid_scale: 0.015,
          mirror_encoder: true}
loss: {name: landau}
composition: pcn
batch_size: 16
steps: 4000
learning_rate: 1.0e-4
lr_decay: 1.0
lr_decay_every: 4000
complete_surface: visible
gt_points: 4096
merge_views_probability: 0  # the control: single views, as the shipped model's training
val_every: 500
val_samples: 128
checkpoint_every: 250
average_from_step: 1
average_every: 100
average_learning_rate: 1.0e-4
seed: 2
num_threads: 1
training_matmul_dtype: float32
low_band_weight: 0.5  # W3's term: both halves of CD-L1 in the low band (losses/low_band.h)
low_band_two_sided: true
low_band: 0.033  # R: the band's lowest third (P: 0.1), where band_sides.py finds 43% of its points miss
