# Session 37, candidate S of docs/results/s37/band_misses/rule.md: P (the shipped model's recipe,
# docs/results/s36/band_from_parent/finetune_p_seed1.yaml) with the band's miss term added; seed 1.
# The parent: git show bbf6fd8:models/online_landau.{pt,yaml} > runs/s36/parent/ (run.sh does it).
dataset: data/cars_splice_ufo_tr
out_dir: runs/s37/band_s_seed1
init_model: runs/s36/parent/online_landau.pt
network: {architecture: seeded, coarse_points: 384, input_seeds: 64, grid_size: 2, grid_scale: 0.015,
          mirror_encoder: true}
loss: {name: landau}
composition: pcn
batch_size: 16
steps: 4000
learning_rate: 1.0e-4
lr_decay: 1.0
lr_decay_every: 4000
complete_surface: visible
gt_points: 4096
merge_views_probability: 0  # the control: single views, as the shipped model's training
val_every: 500
val_samples: 128
checkpoint_every: 250
average_from_step: 1
average_every: 100
average_learning_rate: 1.0e-4
seed: 1
num_threads: 1
training_matmul_dtype: float32
low_band_weight: 0.5  # W3's term: both halves of CD-L1 in the low band (losses/low_band.h)
low_band_two_sided: true
low_band_miss_weight: 0.5  # S: only the band's points over 0.02 from the truth are pulled (losses/low_band.h)
low_band_miss_margin: 0.02
