# The visible surface as ground truth (session 20, issue "Completion quality"): the shipped
# recipe (seeds512_splice_landau.yaml: network, Landau CD, spliced-shape data, 20,000 steps of
# 16) with bfloat16 products, trained and validated against each shape's visible surface
# (visible_complete/: the shell a sensor outside the car could see, sim/visible_surface.h)
# instead of every triangle of its mesh, 11-37% of which lie inside 19 of the 33 training
# meshes (seats, floors, engine bays) where no scan gives evidence.
# Data: lidar_completion dataset --out data/cars_splice --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2 --aug-splice 0.5
dataset: data/cars_splice
out_dir: runs/seeds512_splice_landau_visible_bf16_seed2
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
