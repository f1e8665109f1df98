# Session 36, candidate CP of docs/results/s36/band_clusters/rule.md: session 33's cluster-path recipe
# (git show a9b5517:models/online_landau_clusters.train.yaml) from the weights it started from, with the
# shipped model's band term; seed 1. The parent: git show c577bf0:models/online_landau_clusters.{pt,yaml}
# > runs/s36/parent_clusters/ (run.sh does it).
dataset: data/cars_splice_ufo_tr
out_dir: runs/s36/band_cp_seed1
init_model: runs/s36/parent_clusters/online_landau_clusters.pt
network: {architecture: seeded, coarse_points: 384, input_seeds: 64, grid_size: 2, grid_scale: 0.015}
loss: {name: landau}
composition: pcn
batch_size: 16
steps: 4000
learning_rate: 1.0e-4
lr_decay: 1.0
lr_decay_every: 4000
box_noise_along: 0.14
box_noise_across: 0.056
box_noise_log_scale: 0.2
box_noise_yaw_deg: 4.0
box_flip_probability: 0.5
complete_surface: visible
gt_points: 4096
val_every: 500
val_samples: 128
checkpoint_every: 250
average_from_step: 1
average_every: 100
average_learning_rate: 1.0e-4
seed: 1
num_threads: 1
training_matmul_dtype: bfloat16
low_band_weight: 0.5  # the shipped online_landau.pt's term: both halves of CD-L1 in the low band
low_band_two_sided: true
