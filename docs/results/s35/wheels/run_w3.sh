#!/bin/bash
# Session 35: candidate W3 (docs/results/s35/wheels/rule_w3.md) at one thread, as C ran, then the rule's
# validation rows and the table against W's control C; resumable: rerun it.
cd "$(dirname "$0")/../../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s35/wheels
mkdir -p runs/s35
$B train --config $R/finetune_w3.yaml --resume >> runs/s35/wheels_w3.log 2>&1 || exit 1
[ -f eval/s35/val14_visible_raw_w3/objects.csv ] ||
  EVAL_ROOT=eval/s35 scripts/eval_sets runs/s35/wheels_w3/model.pt w3 val
cp eval/s35/val14_visible_raw_w3/objects.csv $R/rows/val14_visible_raw_w3.csv
{
  echo "# W3 against C (the rule's criteria 1-3), and W3 against the shipped model"
  python3 $R/wheels_paired.py $R/rows/val14_visible_raw_c.csv $R/rows/val14_visible_raw_w3.csv
  python3 $R/wheels_paired.py $R/rows/val14_visible_raw_shipped.csv $R/rows/val14_visible_raw_w3.csv
} > $R/decision_w3.md
