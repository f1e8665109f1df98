#!/bin/bash
# Session 36: read after rule.md's decision (P seed 1 shipped): the single-view sets for P seed 1
# (all 576 test views against both truths, projected; the 200-view protocol; the road-free
# KITTI-sim cars with the real PCN car and the MMD bank) against session 33's rows of the model
# it replaces (the control: seed 1 without the term). About 10 minutes on one core.
set -e
cd "$(dirname "$0")/../../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
D=docs/results/s36/band_from_parent
THREADS=${THREADS:-1} EVAL_ROOT=eval/s36 scripts/eval_sets runs/s36/band_p_seed1/model.pt p_seed1 after
for set in alltest_mesh alltest_visible proto kitti; do
  mkdir -p eval/s36/${set}_shipped
  cp docs/results/s33/rows/${set}_t1.csv eval/s36/${set}_shipped/objects.csv
  python3 scripts/summarize_experiment.py --compare eval/s36/${set}_shipped eval/s36/${set}_p_seed1 \
    > $D/after_${set}.md
  cp eval/s36/${set}_p_seed1/objects.csv $D/rows/${set}_p_seed1.csv
done
