#!/bin/bash
# Session 35: candidate W and its control C (docs/results/s35/wheels/rule.md) side by side at one
# thread each, then the rule's validation rows and the table; resumable: rerun it.
cd "$(dirname "$0")/../../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s35/wheels
mkdir -p runs/s35
for arm in c w; do
  $B train --config $R/finetune_$arm.yaml --resume >> runs/s35/wheels_$arm.log 2>&1 &
done
wait
for arm in c w; do
  [ -f eval/s35/val14_visible_raw_$arm/objects.csv ] ||
    EVAL_ROOT=eval/s35 THREADS=1 scripts/eval_sets runs/s35/wheels_$arm/model.pt $arm val &
done
wait
mkdir -p $R/rows
for arm in c w; do cp eval/s35/val14_visible_raw_$arm/objects.csv $R/rows/val14_visible_raw_$arm.csv; done
cp eval/s33/val14_visible_raw_t1/objects.csv $R/rows/val14_visible_raw_shipped.csv
{
  echo "# W against C (the rule's criteria 1-3), and W and C against the shipped model"
  python3 $R/wheels_paired.py $R/rows/val14_visible_raw_c.csv $R/rows/val14_visible_raw_w.csv
  python3 $R/wheels_paired.py $R/rows/val14_visible_raw_shipped.csv $R/rows/val14_visible_raw_w.csv
  python3 $R/wheels_paired.py $R/rows/val14_visible_raw_shipped.csv $R/rows/val14_visible_raw_c.csv
} > $R/decision.md
