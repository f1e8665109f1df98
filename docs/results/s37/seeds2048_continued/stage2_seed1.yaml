# Session 37, rule GP (docs/results/s37/seeds2048_continued/rule.md), stage 2 of 2, seed 1: the
# shipped model's last stage (P, docs/results/s36/band_from_parent/finetune_p_seed1.yaml: 4,000
# steps at 1e-4 with weights averaged on the 41 source cars, the band term) from stage 1's weights.
dataset: data/cars_splice_ufo_tr
out_dir: runs/s37/seeds2048_p_seed1
init_model: runs/s37/seeds2048_swa_ufo_seed1/model.pt
network: {architecture: seeded, coarse_points: 1920, coarse_hidden: 256, input_seeds: 64, grid_size: 1,
          grid_scale: 0.015, mirror_encoder: true}  # G's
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
