# Session 38, candidate GQ (docs/results/s38/gp_band_weight/rule.md), seed 1: GP's stage 2
# (docs/results/s37/seeds2048_continued/stage2_seed1.yaml) with the band term at weight 1.0, from
# the same stage-1 weights; nothing else changed.
dataset: data/cars_splice_ufo_tr
out_dir: runs/s38/band_gq_seed1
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
low_band_weight: 1.0  # twice P's and GP's 0.5 (session 36's Q on P's network)
low_band_two_sided: true
