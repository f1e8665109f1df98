# Splicing at the shipped budget (session 11, issue "Completion quality"): the shipped model's
# network, loss, schedule and 20,000 steps of 16 (config/train/seeds512_landau.yaml) on the set
# where half of the 31 variants of each training mesh are spliced from two training meshes
# (docs/DATA.md). Its baseline is the shipped configuration's three Landau CD seeds of the loss
# comparison (runs seeds512_landau_seed{1,2,3}); only the data differ.
# Data: lidar_completion dataset --out data/cars_splice --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2 --aug-splice 0.5
dataset: data/cars_splice
out_dir: runs/seeds512_splice_landau_seed1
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
num_threads: 1
