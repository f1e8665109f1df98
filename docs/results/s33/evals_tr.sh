#!/bin/bash
# Session 33: read after trigger_rule.md's decision: the single-view sets (all 576 test views
# against both truths, projected; the 200-view protocol; the road-free KITTI-sim cars with the
# real PCN car and the MMD bank) for both fine-tunes on the set with the three Trigger Rally
# cars, against session 28's rows of the shipped model. About 12 minutes on 2 cores.
set -e
cd "$(dirname "$0")/../../.."
R=docs/results/s33
for s in 1 2; do
  EVAL_ROOT=eval/s33 scripts/eval_sets runs/s33/finetune_tr_seed$s/model.pt t$s after
done
for set in alltest_mesh alltest_visible proto kitti; do
  mkdir -p eval/s33/${set}_shipped
  cp docs/results/s28/rows/${set}_ufo2.csv eval/s33/${set}_shipped/objects.csv
  python3 scripts/summarize_experiment.py --compare eval/s33/${set}_shipped,eval/s33/${set}_shipped \
    eval/s33/${set}_t1,eval/s33/${set}_t2 > $R/after_${set}_t.md
  python3 scripts/summarize_experiment.py --compare eval/s33/${set}_shipped eval/s33/${set}_t1 \
    > $R/after_${set}_t1.md
  for s in 1 2; do cp eval/s33/${set}_t$s/objects.csv $R/rows/${set}_t$s.csv; done
done
