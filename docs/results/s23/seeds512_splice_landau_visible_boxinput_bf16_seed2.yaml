# The box as a second input (session 23, issue "Completion quality"): session 20's shipped recipe
# (seeds512_splice_landau_visible_bf16.yaml: seeded network, Landau CD, spliced shapes, visible
# surface, 20,000 steps of 16, bfloat16 products) with network.box_input: the box's width and
# height over its length (BoxProportions) enter the global feature through a small MLP. The
# exact-box path (tracks, PCN's KITTI protocol) always has the box, and a sparse scan shows
# neither the far side nor the roof; CD-L1's coverage half is lost where the car is not seen.
# box_proportion_noise: the network is told each box with a 2% log-normal error on width and
# height, as labelled boxes are a little loose or tight.
# Data: lidar_completion dataset --out data/cars_splice --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2 --aug-splice 0.5
dataset: data/cars_splice
out_dir: runs/seeds512_splice_landau_visible_boxinput_bf16_seed2
network: {architecture: seeded, coarse_points: 384, input_seeds: 64, grid_size: 2, grid_scale: 0.015, box_input: true}
loss: {name: landau}
composition: pcn        # coarse + alpha * fine, PCN's alpha schedule
batch_size: 16
steps: 20000
learning_rate: 1.0e-3
lr_decay: 0.7
lr_decay_every: 2000
complete_surface: visible
box_proportion_noise: 0.02
gt_points: 4096         # random subset of the 16384-point visible-surface cloud per sample and step
val_every: 1000
val_samples: 128
checkpoint_every: 500
seed: 2
num_threads: 1
training_matmul_dtype: bfloat16
