# Architecture candidate (session 6, issue "Completion quality"): the seeded network with 512
# folding seeds of 4 points (2 x 2 grid) instead of 128 seeds of 16 (4 x 4): 384 predicted + 64
# input + 64 mirrored seeds, the same 2,048 output points. Seeds spread over the car by
# construction, so the output should clump less (recall was the short part of F1).
# Same data, loss, schedule and budget as candidate_seeded_2k.yaml.
# Data: lidar_completion dataset --out data/cars_aug --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2
dataset: data/cars_aug
out_dir: runs/bf16/m33_seed2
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
seed: 2
num_threads: 2
source_meshes: 33
source_mesh_seed: 2
training_matmul_dtype: bfloat16
