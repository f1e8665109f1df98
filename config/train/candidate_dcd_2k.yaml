# Candidate (session 11, issue "Completion quality"; not run yet): the shipped network and Landau
# CD with DCD (density-aware CD, Wu et al. 2021) added on the fine output as a second term
# (aux_loss), the lever left in docs/RESULTS.md against the output's clumping (recall is the short
# part of F1). alpha 1000 and lambda 1 are DCD's public defaults for unit-scale clouds (ours: car
# length 1); at the seed paper's alpha 40 the term is nearly a weighted CD-L2 (alpha d^2 ~ 0.01).
# Everything else as candidate_seeds512i64_2k.yaml. Run at least two seeds against the baseline's
# two (docs/RESULTS.md, splicing: the 2,000-step seed spread is 0.75 test CD-L1).
# Data: lidar_completion dataset --out data/cars_aug --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2
dataset: data/cars_aug
out_dir: runs/candidate_dcd_2k
network: {architecture: seeded, coarse_points: 384, input_seeds: 64, grid_size: 2, grid_scale: 0.015}
loss: {name: landau}
aux_loss: {name: dcd, params: {alpha: 1000, lambda: 1}}   # DCD's public defaults
aux_weight: 0.05        # DCD's gradient per point, 2 alpha d e^(-alpha d^2), is ~24 at d = 0.015 (Landau CD's ~1)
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
seed: 1
num_threads: 1
