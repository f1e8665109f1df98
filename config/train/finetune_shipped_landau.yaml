# Fine-tuning the shipped model (models/online_landau.pt) on your own data set: its network as
# its manifest has it, the shipped recipe's last phase (a constant 1e-4, weights averaged every
# 100 steps). Set `dataset` to a folder made by `lidar_completion dataset` (or kitti-cars plus
# your complete clouds) and `out_dir`; then `lidar_completion train --config THIS`, `--resume`
# after an interruption. Session 31's fine-tunes (docs/results/s31/) were this recipe on the model
# of their time (without the band term).
dataset: data/cars_splice_ufo_tr
out_dir: runs/finetune_shipped_landau
init_model: models/online_landau.pt
network: {architecture: seeded, coarse_points: 1920, coarse_hidden: 256, input_seeds: 64, grid_size: 1,
          grid_scale: 0.015, mirror_encoder: true}  # the shipped model's since session 38
loss: {name: landau}
composition: pcn
batch_size: 16
steps: 4000
learning_rate: 1.0e-4
lr_decay: 1.0
lr_decay_every: 4000
complete_surface: visible
gt_points: 4096
val_every: 500
val_samples: 128
checkpoint_every: 250
average_from_step: 1
average_every: 100
average_learning_rate: 1.0e-4
seed: 1
num_threads: 2
low_band_weight: 1.0     # the shipped last phase's wheels' band term (session 38): both halves of
low_band_two_sided: true # CD-L1 in the truth's lowest 0.1 of height; 0 drops it
