#!/bin/bash
# Session 25: the canonical side, seeds 1 and 2 side by side at 1 thread each (rule:
# canonical_side_rule.md). Resumable: rerun it. On a fresh machine first copy the committed
# checkpoints: cp -r docs/results/s25/runs/* runs/ (data: the dataset line in the config's header).
cd "$(dirname "$0")/../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
mkdir -p runs/s25
$B train --config config/train/seeds512_splice_landau_visible_canonside.yaml --resume >> runs/s25/train_canonside_seed1.log 2>&1 &
$B train --config docs/results/s25/seeds512_splice_landau_visible_canonside_seed2.yaml --resume >> runs/s25/train_canonside_seed2.log 2>&1 &
wait
