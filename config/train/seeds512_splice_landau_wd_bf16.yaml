# Decoupled weight decay on the shipped recipe (session 18, issue "Completion quality"): the
# shipped model's network, Landau CD, spliced-shape data, schedule and 20,000 steps of 16
# (config/train/seeds512_splice_landau.yaml) with weight_decay 0.1 (AdamW's decoupled form: each
# weight shrinks by learning_rate x 0.1 per step), against fitting the 33 source cars too closely
# (twice the steps made the unseen test cars worse, session 17), and bfloat16 products (level with
# float32 at 2,000 and 20,000 steps, session 16) so that two seeds fit a session.
# Data: lidar_completion dataset --out data/cars_splice --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2 --aug-splice 0.5
dataset: data/cars_splice
out_dir: runs/seeds512_splice_landau_wd_bf16_seed1
network: {architecture: seeded, coarse_points: 384, input_seeds: 64, grid_size: 2, grid_scale: 0.015}
loss: {name: landau}
composition: pcn        # coarse + alpha * fine, PCN's alpha schedule
batch_size: 16
steps: 20000
learning_rate: 1.0e-3
lr_decay: 0.7
lr_decay_every: 2000
weight_decay: 0.1
gt_points: 4096         # random subset of the 16384-point complete cloud per sample and step
val_every: 1000
val_samples: 128
checkpoint_every: 500
seed: 1
num_threads: 1
training_matmul_dtype: bfloat16
