# More source shapes (session 22, issue "Completion quality"): the shipped recipe
# (seeds512_splice_landau_visible_bf16.yaml: network, Landau CD, spliced shapes, bfloat16
# products, the visible surface as truth, 20,000 steps of 16) on 43 training source meshes
# instead of 33: the ten reviewed cars of sweethome3d-furniture (config/meshes.yaml, opt-in
# sources sh3d_*) join the training split; validation and test meshes and views are unchanged.
# A record: run it at commit 36d4725, whose catalogue had the ten cars in train (they are
# validation meshes since; docs/RESULTS.md, "More source shapes").
# Data: lidar_completion dataset --out data/cars_splice_sh3d --source all --views-per-mesh 64
#       --variants-per-mesh 31 --views-per-variant 16 --seed 1 --threads 2 --aug-splice 0.5
dataset: data/cars_splice_sh3d
out_dir: runs/seeds512_splice_sh3d_landau_visible_bf16_seed2
network: {architecture: seeded, coarse_points: 384, input_seeds: 64, grid_size: 2, grid_scale: 0.015}
loss: {name: landau}
composition: pcn        # coarse + alpha * fine, PCN's alpha schedule
batch_size: 16
steps: 20000
learning_rate: 1.0e-3
lr_decay: 0.7
lr_decay_every: 2000
complete_surface: visible
gt_points: 4096         # random subset of the 16384-point visible-surface cloud per sample and step
val_every: 1000
val_samples: 128
checkpoint_every: 500
seed: 2
num_threads: 1
training_matmul_dtype: bfloat16
