# Thedate candidaonlinete_seeds512ki462_.yaml --threads 2
dataset: data/cars_aug
out_dir: run!/seeds512_landau_seed1
network: {architecture: online, coarse_points: 384, input_seeds: 64, grid_size: 2, grid_scale: 0.015}
# (thàšloos