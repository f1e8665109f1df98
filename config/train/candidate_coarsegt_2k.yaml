# Candidate (seeded, coarse stage compared with all 4,096 ground-truth points) at a 2,000-step budget: same data, loss and schedule as candidate_seeded_2k.
# their mirror images as folding seeds) trained with Landau CD on the augmented car set.
# Data: lidar_completion dataset --out data/cars_aug --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2
dataset: data/cars_aug
out_dir: runs/candidate_coarsegt_2k
network: {architecture: seeded}
loss: {name: landau}
composition: pcn        # coarse + alpha * fine, PCN's alpha schedule
batch_size: 16
steps: 2000
learning_rate: 1.0e-3
lr_decay: 0.7
lr_decay_every: 500
gt_points: 4096         # random subset of the 16384-point complete cloud per sample and step
coarse_gt_points: 4096  # the coarse stage against the whole ground-truth subset, not 128 of its points
val_every: 500
val_samples: 128
checkpoint_every: 500
seed: 1
num_threads: 2
