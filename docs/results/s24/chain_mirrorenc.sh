#!/bin/bash
# Session 24: the mirror encoder (network.mirror_encoder), seeds 1 and 2 side by side at 1 thread
# each, as session 20's two runs of the same recipe without it. Resumable: rerun it. On a fresh
# machine first copy the committed checkpoints: cp -r docs/results/s24/runs/* runs/
# (data: the dataset line in the config's header; it is deterministic).
cd "$(dirname "$0")/../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
mkdir -p runs/s24
$B train --config config/train/seeds512_splice_landau_visible_mirrorenc.yaml --resume >> runs/s24/train_mirrorenc_seed1.log 2>&1 &
$B train --config docs/results/s24/seeds512_splice_landau_visible_mirrorenc_seed2.yaml --resume >> runs/s24/train_mirrorenc_seed2.log 2>&1 &
wait
