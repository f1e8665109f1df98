#!/bin/bash
# Session 31: the four fine-tunes of docs/results/s31/merged_views_rule.md, two at a time at one
# thread each (seed 2's merged and control first). Resumable: rerun it. Run from anywhere.
cd "$(dirname "$0")/../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
docs/results/s28/data_ufo.sh || exit 1
mkdir -p runs/s31
for s in 2 1; do
  for arm in merged control; do
    nice -n "${NICE:-0}" $B train --resume --config docs/results/s31/finetune_${arm}_seed$s.yaml \
      >> runs/s31/train_${arm}_seed$s.log 2>&1 &
  done
  wait
done
