# Session 38, candidate GK (docs/results/s38/clusters_g/rule.md), stage 1 of 2, seed 1: the cluster
# path model's from-scratch recipe (config/train/seeds512_splice_landau_boxnoise4x_visible_bf16.yaml,
# session 22) with G's decoder (docs/results/s37/seeds2048/): 2,048 seeds of one point instead of
# 512 of four, the coarse layer 256 wide. No mirror encoder, as the cluster path's model (a noisy
# box's mirror plane is wrong, session 26). Same data, steps, schedule, box noise and products.
dataset: data/cars_splice
out_dir: runs/s38/gk_scratch_seed1
network: {architecture: seeded, coarse_points: 1920, coarse_hidden: 256, input_seeds: 64, grid_size: 1,
          grid_scale: 0.015}
loss: {name: landau}
composition: pcn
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
gt_points: 4096
val_every: 1000
val_samples: 128
checkpoint_every: 500
seed: 1
num_threads: 1
training_matmul_dtype: bfloat16
