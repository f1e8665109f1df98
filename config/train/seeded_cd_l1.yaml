# The loss comparison at the shipped budget (issues "Completion quality" and "The paper's claim"):
# the shipped configuration (seeded network, augmented set, 20,000 steps) with CD-L1.
# Data: lidar_completion dataset --out data/cars_aug --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2
dataset: data/cars_aug
out_dir: runs/seeded_cd_l1_seed1
network: {architecture: seeded}
loss: {name: cd_l1}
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
