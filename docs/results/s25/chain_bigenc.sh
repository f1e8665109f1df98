#!/bin/bash
# Session 25: the encoder twice as wide on the mirror-encoder recipe, seeds 1 and 2 side by side
# at 1 thread each (rule: bigenc_rule.md). Resumable: rerun it. On a fresh machine first copy the
# committed checkpoints: cp -r docs/results/s25/runs/* runs/ (data: the dataset line in the
# config's header; it is deterministic).
cd "$(dirname "$0")/../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
mkdir -p runs/s25
$B train --config config/train/seeds512_splice_landau_visible_mirrorenc_bigenc.yaml --resume >> runs/s25/train_bigenc_seed1.log 2>&1 &
$B train --config docs/results/s25/seeds512_splice_landau_visible_mirrorenc_bigenc_seed2.yaml --resume >> runs/s25/train_bigenc_seed2.log 2>&1 &
wait
