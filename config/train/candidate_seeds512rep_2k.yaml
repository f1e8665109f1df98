# Candidate (session 9, issue "Completion quality"): the shipped 512-seed network with a repulsion
# term on the fine output (losses/repulsion.h: weight 1, radius 0.03, about the spacing of 2,048
# points on a car's surface). The error anatomy (docs/RESULTS.md) says recall is short because the
# output clumps; this pushes clumped points apart. Everything else as candidate_seeds512i64_2k.yaml
# (its per-object rows are committed: the pairing baseline).
# Data: lidar_completion dataset --out data/cars_aug --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2
dataset: data/cars_aug
out_dir: runs/candidate_seeds512rep_2k
network: {architecture: seeded, coarse_points: 384, input_seeds: 64, grid_size: 2, grid_scale: 0.015}
loss: {name: landau}
composition: pcn        # coarse + alpha * fine, PCN's alpha schedule
repulsion_weight: 1.0
repulsion_radius: 0.03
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
