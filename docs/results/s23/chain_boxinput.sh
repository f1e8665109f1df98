#!/bin/bash
# Session 23: the box as a second input (network.box_input), seeds 1 and 2 side by side at
# 1 thread each, as session 20's two runs of the same recipe without it. Resumable: rerun it.
cd "$(dirname "$0")/../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
mkdir -p runs/s23
$B train --config config/train/seeds512_splice_landau_visible_boxinput_bf16.yaml --resume > runs/s23/boxinput_seed1.log 2>&1 &
$B train --config docs/results/s23/seeds512_splice_landau_visible_boxinput_bf16_seed2.yaml --resume > runs/s23/boxinput_seed2.log 2>&1 &
wait
