# The online CPU model trained with landau (the loss comparison of docs/RESULTS.md).
# Data: lidar_completion dataset --out data/cars --views-per-mesh 64 --seed 1 --threads 2
dataset: data/cars
out_dir: runs/online_landau_seed1
network: {architecture: online}
loss: {name: landau}
composition: pcn        # coarse + alpha * fine, PCN's alpha schedule
batch_size: 16
steps: 3000
learning_rate: 1.0e-3
lr_decay: 0.7
lr_decay_every: 600
gt_points: 4096         # random subset of the 16384-point complete cloud per sample and step
val_every: 250
val_samples: 64
checkpoint_every: 250
seed: 1
num_threads: 2
