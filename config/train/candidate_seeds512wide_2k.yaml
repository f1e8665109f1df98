# Architecture candidate (session 7, issue "Completion quality"): the shipped 512-seed network
# (384 predicted + 64 input + 64 mirrored seeds of 2 x 2) with the folding twice as wide
# (fold_hidden 256), as candidate_wide_2k.yaml was for the 128-seed network (-0.34 test CD-L1 at
# equal steps, 1.62x the cost per step). Same data, loss, schedule and budget as
# candidate_seeds512i64_2k.yaml, its baseline.
# Data: lidar_completion dataset --out data/cars_aug --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2
dataset: data/cars_aug
out_dir: runs/candidate_seeds512wide_2k
network: {architecture: seeded, coarse_points: 384, input_seeds: 64, grid_size: 2, grid_scale: 0.015, fold_hidden: 256}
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
num_threads: 1
