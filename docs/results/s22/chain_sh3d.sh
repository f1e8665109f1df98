#!/bin/bash
# Session 22: the shipped recipe on 43 training source meshes (the ten sweethome3d-furniture
# cars added), seeds 1 and 2 side by side at 1 thread each, as session 20's baseline runs were
# (resumable: run again after a stop). A record: run it at commit 36d4725, whose catalogue had
# the ten cars in train (they are validation meshes since).
cd "$(dirname "$0")/../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
mkdir -p runs/s22
$B dataset --out data/cars_splice_sh3d --source all --views-per-mesh 64 --variants-per-mesh 31 \
  --views-per-variant 16 --seed 1 --threads 2 --aug-splice 0.5 > /dev/null
$B train --config docs/results/s22/seeds512_splice_sh3d_landau_visible_bf16.yaml --resume \
  > runs/s22/sh3d_seed1.log 2>&1 &
$B train --config docs/results/s22/seeds512_splice_sh3d_landau_visible_bf16_seed2.yaml --resume \
  > runs/s22/sh3d_seed2.log 2>&1 &
wait
