# The shipped configuration (seeds512_splice_landau.yaml: the 512-seed network, Landau CD,
# 20,000 steps of 16 on the spliced set) with DCD (density-aware CD, Wu et al. 2021) added on the
# fine output as a second term (aux_loss), against the output's clumping: recall is the short
# part of F1 (docs/RESULTS.md). Session 12, issue "Completion quality"; the 2,000-step candidate
# (candidate_dcd_2k.yaml) was not run, because the 2,000-step seed spread (0.75 test CD-L1) is
# larger than the effects it would have to show. Its baseline: the two splice seeds.
# Data: lidar_completion dataset --out data/cars_splice --views-per-mesh 64 --variants-per-mesh 31
#       --views-per-variant 16 --seed 1 --threads 2 --aug-splice 0.5
dataset: data/cars_splice
out_dir: runs/seeds512_splice_landau_dcd_seed1
network: {architecture: seeded, coarse_points: 384, input_seeds: 64, grid_size: 2, grid_scale: 0.015}
loss: {name: landau}
aux_loss: {name: dcd, params: {alpha: 1000, lambda: 1}}   # DCD's public defaults
aux_weight: 0.05        # DCD's gradient per point, 2 alpha d e^(-alpha d^2), is ~24 at d = 0.015 (Landau CD's ~1)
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
seed: 1
num_threads: 1
