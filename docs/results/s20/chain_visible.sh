#!/bin/bash
# Session 20: the visible-surface ground truth, seeds 1 and 2 side by side at 1 thread each.
# (Seed 2's config, runs/s20/..._seed2.yaml, is committed as docs/results/s20/seeds512_splice_landau_visible_bf16_seed2.yaml.)
cd /work/main
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
$B train --config config/train/seeds512_splice_landau_visible_bf16.yaml --resume > runs/s20/visible_seed1.log 2>&1 &
$B train --config runs/s20/seeds512_splice_landau_visible_bf16_seed2.yaml --resume > runs/s20/visible_seed2.log 2>&1 &
wait
