# Candidate (seeded, encoder twice as wide: 64-128-256-512 global features) at a 2,000-step budget: same data, loss and schedule as candidate_seeded_2k.
# their mirror images as folding seeds) trained with Landau CD on the augmented car set.
# Data: lidar_completion dataset --out data/cars_aug --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2
dataset: data/cars_aug
out_dir: runs/candidate_bigenc_2k
network: {architecture: seeded, encoder1_hidden: 64, encoder1_out: 128, encoder2_hidden: 256, global_features: 512}
loss: {name: landau}
composition: pcn        # coarse + alpha * fine, PCN's alpha schedule
batch_size: 16
steps: 2000
learning_rate: 1.0e-3
lr_decay: 0.7
lr_decay_every: 500
gt_points: 4096         # random subset of the 16384-point complete cloud per sample and step
val_every: 500
val_samples: 128
checkpoint_every: 500
seed: 1
num_threads: 2
