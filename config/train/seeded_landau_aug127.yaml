# The augmentation ablation of the shipped model (issue "Completion quality"): the same network,
# loss, schedule and budget as seeded_landau.yaml on 4x as many deformed variants per training
# mesh (127 instead of 31; 8 views each instead of 16, so 1.9x the views and 4x the shapes).
# Data: lidar_completion dataset --out data/cars_aug127 --views-per-mesh 64 --variants-per-mesh 127
#       --views-per-variant 8 --seed 1 --threads 2
dataset: data/cars_aug127
out_dir: runs/seeded_landau_aug127_seed1
network: {architecture: seeded}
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
