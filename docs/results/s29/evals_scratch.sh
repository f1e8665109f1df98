#!/bin/bash
# Session 29: session 28's from-scratch runs on the 38 source meshes (scratch1, scratch2) against
# the shipped continuation on the same set (ufo1, ufo2: rows committed in docs/results/s28/rows/).
# Folders under eval/s29/. Then the rule's comparison (docs/results/s28/ufoai_scratch_rule.md):
#   python3 scripts/summarize_experiment.py --compare \
#     eval/s29/val14_visible_raw_ufo1,eval/s29/val14_visible_raw_ufo2 \
#     eval/s29/val14_visible_raw_scratch1,eval/s29/val14_visible_raw_scratch2
# Usage: evals_scratch.sh [val|after] (default val: the rule's rows; after: read after the
# decision, scripts/eval_sets's "after" sets).
cd "$(dirname "$0")/../../.."
export EVAL_ROOT=eval/s29
for s in 1 2; do
  mkdir -p $EVAL_ROOT/val14_visible_raw_ufo$s
  cp docs/results/s28/rows/val14_visible_raw_ufo$s.csv $EVAL_ROOT/val14_visible_raw_ufo$s/objects.csv
done
status=0
for s in 1 2; do
  scripts/eval_sets runs/seeds512_splice_ufo_landau_visible_mirrorenc_swa_seed$s/model.pt \
    scratch$s "${1:-val}" || status=1
done
exit $status
