# Session 16 (issue "Completion quality"): the shipped configuration
# (seeds512_splice_landau.yaml: network, Landau CD, schedule, 20,000 steps of 16, spliced-shape
# data) with the folding twice as wide (fold_hidden 256; session 5: -2% CD-L1 at equal steps,
# but 1.6x the cost per step in float32) and its products in bfloat16 while training, which
# brings its step to about the float32 cost of the narrow folding (docs/BENCHMARKS.md).
# Data: lidar_completion dataset --out data/cars_splice --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2 --aug-splice 0.5
dataset: data/cars_splice
out_dir: runs/seeds512w256_splice_landau_bf16_seed2
network: {architecture: seeded, coarse_points: 384, input_seeds: 64, grid_size: 2, grid_scale: 0.015,
          fold_hidden: 256}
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
seed: 2
num_threads: 2
training_matmul_dtype: bfloat16
