# Session 28: session 27's weight-averaging recipe (the mirror-encoder runs continued from their
# step-20,000 checkpoints for 4,000 steps at 1e-4, 40 snapshots averaged) on a training set with
# UFO:AI's five reviewed cars added to the 33 source meshes (38; config/meshes.yaml, source ufoai).
# Rule: docs/results/s28/ufoai_rule.md. Run: docs/results/s28/chain_ufo.sh (both seeds).
# Data: lidar_completion dataset --out data/cars_splice_ufo --source flightgear torcs opencity ufoai
#       --views-per-mesh 64 --variants-per-mesh 31 --views-per-variant 16 --seed 1 --threads 2
#       --aug-splice 0.5
dataset: data/cars_splice_ufo
out_dir: runs/seeds512_splice_landau_visible_mirrorenc_swa_ufo_seed2
network: {architecture: seeded, coarse_points: 384, input_seeds: 64, grid_size: 2, grid_scale: 0.015,
          mirror_encoder: true}
loss: {name: landau}
composition: pcn        # coarse + alpha * fine, PCN's alpha schedule
batch_size: 16
steps: 24000
learning_rate: 1.0e-3
lr_decay: 0.7
lr_decay_every: 2000
complete_surface: visible
gt_points: 4096         # random subset of the 16384-point visible-surface cloud per sample and step
val_every: 1000
val_samples: 128
checkpoint_every: 500
average_from_step: 20000
average_every: 100
average_learning_rate: 1.0e-4
seed: 2
num_threads: 1
training_matmul_dtype: float32
