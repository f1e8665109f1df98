# The paper's KITTI backbone at a budget this machine can run (issue "The paper's claim"):
# FoldingNet with a 45 x 45 grid (2,025 points, the online models' density, instead of the
# paper's 128 x 128 = 16,384) and 2,000 steps of 16 (a tenth of the seeds512 budget): 1.75 s
# per step on 2 threads (docs/RESULTS.md), about an hour per run. A smaller-budget arm, reported
# as such: the base of scripts/experiment --backbone foldingnet45.
# Data: lidar_completion dataset --out data/cars_aug --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2
dataset: data/cars_aug
out_dir: runs/foldingnet45_landau_seed1
network: {architecture: foldingnet, grid_size: 45}
loss: {name: landau}
composition: pcn        # coarse + alpha * fine, PCN's alpha schedule
batch_size: 16
steps: 2000
learning_rate: 1.0e-3
lr_decay: 0.7
lr_decay_every: 200
gt_points: 4096         # random subset of the 16384-point complete cloud per sample and step
val_every: 250
val_samples: 128
checkpoint_every: 250
seed: 1
num_threads: 2
