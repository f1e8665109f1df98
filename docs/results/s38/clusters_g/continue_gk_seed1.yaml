# Session 38, candidate GK (docs/results/s38/clusters_g/rule.md), stage 2 of 2, seed 1: the shipped
# cluster model's continuation (docs/results/s33/finetune_clusters_seed1.yaml: 4,000 steps at 1e-4 with
# weights averaged every 100, on the 41 source cars) from stage 1's model.
dataset: data/cars_splice_ufo_tr
out_dir: runs/s38/gk_seed1
init_model: runs/s38/gk_scratch_seed1/model.pt
network: {architecture: seeded, coarse_points: 1920, coarse_hidden: 256, input_seeds: 64, grid_size: 1,
          grid_scale: 0.015}  # G's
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
