#!/bin/bash
# Session 38: read after rule.md's decision (GQ seed 1 shipped): the single-view sets for GQ seed 1
# (all 576 test views against both truths, projected; the 200-view protocol; the road-free
# KITTI-sim cars with the real PCN car and the MMD bank) against P seed 1's rows (the model it
# replaces, docs/results/s36/band_from_parent/rows). About 10 minutes on one core.
set -e
cd "$(dirname "$0")/../../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
D=docs/results/s38/gp_band_weight
[ -f eval/s38/kitti_gq_seed1/objects.csv ] ||
  THREADS=${THREADS:-1} EVAL_ROOT=eval/s38 scripts/eval_sets runs/s38/band_gq_seed1/model.pt gq_seed1 after
for set in alltest_mesh alltest_visible proto kitti; do
  mkdir -p eval/s38/${set}_shipped
  cp docs/results/s36/band_from_parent/rows/${set}_p_seed1.csv eval/s38/${set}_shipped/objects.csv
  python3 scripts/summarize_experiment.py --compare eval/s38/${set}_shipped eval/s38/${set}_gq_seed1 \
    > $D/after_${set}.md
  cp eval/s38/${set}_gq_seed1/objects.csv $D/rows/${set}_gq_seed1.csv
done
