# Session 35, seed 4 of rule_w3_confirm.md; control C of docs/results/s35/wheels/rule.md: session 33's shipped recipe again from the
# shipped model (4,000 steps at 1e-4, weights averaged, single views).
dataset: data/cars_splice_ufo_tr
out_dir: runs/s35/wheels_c_seed4
init_model: models/online_landau.pt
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
seed: 4
num_threads: 1
training_matmul_dtype: float32
