# Four times the measured box noise against the visible surface (session 22): the 3x run
# (seeds512_splice_landau_boxnoise3x_visible_bf16.yaml, the shipped clusters model since
# session 22) with every sigma x4/3 (along 0.14, across 0.056, log scale 0.2, yaw 4 degrees):
# 2x -> 3x gained 1.32 CD-L1 on drives past the 14 validation meshes, so the trend may go on.
# Data: lidar_completion dataset --out data/cars_splice --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2 --aug-splice 0.5
dataset: data/cars_splice
out_dir: runs/seeds512_splice_landau_boxnoise4x_visible_bf16_seed1
network: {architecture: seeded, coarse_points: 384, input_seeds: 64, grid_size: 2, grid_scale: 0.015}
loss: {name: landau}
composition: pcn        # coarse + alpha * fine, PCN's alpha schedule
batch_size: 16
steps: 20000
learning_rate: 1.0e-3
lr_decay: 0.7
lr_decay_every: 2000
box_noise_along: 0.14
box_noise_across: 0.056
box_noise_log_scale: 0.2
box_noise_yaw_deg: 4.0
box_flip_probability: 0.5
complete_surface: visible
gt_points: 4096         # random subset of the 16384-point visible-surface cloud per sample and step
val_every: 1000
val_samples: 128
checkpoint_every: 500
seed: 1
num_threads: 2
training_matmul_dtype: bfloat16
