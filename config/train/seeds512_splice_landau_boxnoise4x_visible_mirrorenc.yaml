# The cluster path's model with the mirror encoder (session 25): the shipped clusters recipe
# (seeds512_splice_landau_boxnoise4x_visible_bf16.yaml: 4x the measured box noise, against the
# visible surface) with network.mirror_encoder, which the tracks model ships with since session
# 25. With noisy boxes the canonical z = 0 plane is only near the car's plane of symmetry, so
# whether the mirror image still helps is the question. float32 products (this machine's CPU
# has no bfloat16 products that accumulate in float).
# Data: lidar_completion dataset --out data/cars_splice --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2 --aug-splice 0.5
dataset: data/cars_splice
out_dir: runs/seeds512_splice_landau_boxnoise4x_visible_mirrorenc_seed1
network: {architecture: seeded, coarse_points: 384, input_seeds: 64, grid_size: 2, grid_scale: 0.015,
          mirror_encoder: true}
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
training_matmul_dtype: float32
