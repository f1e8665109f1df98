# The seeded network with 512 folding seeds of 4 points (384 predicted + 64 input + 64 mirrored,
# 2 x 2 grid) instead of 128 of 16, trained as the shipped model (Landau CD, 20,000 steps of 16,
# the augmented car set): the long run of the session-6 candidate candidate_seeds512i64_2k.yaml.
# Data: lidar_completion dataset --out data/cars_aug --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2
dataset: data/cars_aug
out_dir: runs/bf16/seeds512_landau_seed1
network: {architecture: seeded, coarse_points: 384, input_seeds: 64, grid_size: 2, grid_scale: 0.015}
loss: {name: landau}
composition: pcn        # coarse + alpha * fine, PCN's alpha schedule
batch_size: 16
steps: 20000
learning_rate: 1.0e-3
lr_decay: 0.7
lr_decay_every: 2000
gt_points: 4096         # random subset of the 16384-point complete cloud per sample and step
val_every: 1000
val_samples: 128
checkpoint_every: 500
seed: 1
num_threads: 2
training_matmul_dtype: bfloat16
