# Session 33: the control of clusters_rule.md's addendum: the same fine-tune of the cluster path's
# model (4,000 steps at 1e-4, weights averaged every 100 steps, its box noise and bfloat16 products)
# on the 33 source meshes it was trained on (data/cars_splice), seed 2. Run: chain_clusters_control.sh.
dataset: data/cars_splice
out_dir: runs/s33/finetune_clusters_control_seed2
init_model: runs/s33/clusters_s22/online_landau_clusters.pt  # session 22's weights (git show c791db2:models/online_landau_clusters.pt)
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
seed: 2
num_threads: 1
training_matmul_dtype: bfloat16
