# Candidate (session 11, issue "Completion quality"): the shipped network (512 folding seeds of
# 4 points) on a set where half of the 31 variants of each training mesh are spliced from two
# training meshes (the front of one, the rear of another; docs/DATA.md), so that the model sees
# shapes no single source has. Same network, loss, schedule, budget and number of views as
# candidate_seeds512i64_2k.yaml; only the data differ.
# Data: lidar_completion dataset --out data/cars_splice --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2 --aug-splice 0.5
dataset: data/cars_splice
out_dir: runs/candidate_splice_2k
network: {architecture: seeded, coarse_points: 384, input_seeds: 64, grid_size: 2, grid_scale: 0.015}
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
