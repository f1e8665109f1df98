# Box noise on the shipped recipe (session 19, issue "Completion quality"): the shipped model's
# network, Landau CD, spliced-shape data, schedule and 20,000 steps of 16
# (config/train/seeds512_splice_landau.yaml), each training view and its ground truth moved
# together by the error of a box fitted to a cluster (core/vehicle_box.h), so that a model for
# the cluster segmenter's boxes (launch/robot.launch) learns to place the car from its points.
# Sigmas (canonical frame, car length 1) from the vehicle boxes' errors on the tuning drive
# (lidar_completion segment-eval --split train --seed 2 --frames 40, median absolute error / 0.674):
# along 0.037, across 0.014, log scale 0.069 (taken as 0.05: the tail is the boxes grown to the
# prior), yaw 0.5 degrees (taken as 1); the heading is a coin toss, as a cluster's box cannot
# tell front from back. bfloat16 products (level with float32 at 2,000 and 20,000 steps,
# session 16).
# Data: lidar_completion dataset --out data/cars_splice --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2 --aug-splice 0.5
dataset: data/cars_splice
out_dir: runs/seeds512_splice_landau_boxnoise_bf16_seed1
network: {architecture: seeded, coarse_points: 384, input_seeds: 64, grid_size: 2, grid_scale: 0.015}
loss: {name: landau}
composition: pcn        # coarse + alpha * fine, PCN's alpha schedule
batch_size: 16
steps: 20000
learning_rate: 1.0e-3
lr_decay: 0.7
lr_decay_every: 2000
box_noise_along: 0.035
box_noise_across: 0.014
box_noise_log_scale: 0.05
box_noise_yaw_deg: 1.0
box_flip_probability: 0.5
gt_points: 4096         # random subset of the 16384-point complete cloud per sample and step
val_every: 1000
val_samples: 128
checkpoint_every: 500
seed: 1
num_threads: 2
training_matmul_dtype: bfloat16
