# Session 17 (issue "Completion quality"): the shipped configuration (seeds512_splice_landau.yaml:
# network, Landau CD, spliced-shape data, batch 16) trained for twice the steps, 40,000, with the
# learning-rate decay stretched to match (x0.7 every 4,000 steps: the same final rate after twice
# as many steps at each rate), affordable with bfloat16 products while training
# (docs/BENCHMARKS.md). The question: is the shipped model's budget the limit, or its 33 sources?
# Data: lidar_completion dataset --out data/cars_splice --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2 --aug-splice 0.5
dataset: data/cars_splice
out_dir: runs/seeds512_splice_landau_40k_bf16_seed2
network: {architecture: seeded, coarse_points: 384, input_seeds: 64, grid_size: 2, grid_scale: 0.015}
loss: {name: landau}
composition: pcn        # coarse + alpha * fine, PCN's alpha schedule
batch_size: 16
steps: 40000
learning_rate: 1.0e-3
lr_decay: 0.7
lr_decay_every: 4000
gt_points: 4096         # random subset of the 16384-point complete cloud per sample and step
val_every: 1000
val_samples: 128
checkpoint_every: 500
seed: 2
num_threads: 1
training_matmul_dtype: bfloat16
