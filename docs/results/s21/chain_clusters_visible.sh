#!/bin/bash
# Session 21: the cluster path's model retrained against the visible surface, box noise 2x and
# 3x the measured sigmas, side by side at 1 thread each (resumable: run again after a stop).
cd "$(dirname "$0")/../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
mkdir -p runs/s21
for x in 2x 3x; do
  $B train --config config/train/seeds512_splice_landau_boxnoise${x}_visible_bf16.yaml --resume \
    > runs/s21/boxnoise${x}_visible.log 2>&1 &
done
wait
