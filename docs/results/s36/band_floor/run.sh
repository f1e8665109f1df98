#!/bin/bash
# Session 36: candidate R of rule.md, both seeds at one thread each, then the validation rows;
# resumable: rerun it. The rule's tables: decide.sh val|test.
cd "$(dirname "$0")/../../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE THREADS=1 EVAL_ROOT=eval/s36
B=build/devel/lib/lidar_completion/lidar_completion
D=docs/results/s36/band_floor
mkdir -p runs/s36/parent eval/s36
for ext in pt yaml; do
  [ -f runs/s36/parent/online_landau.$ext ] ||
    git show bbf6fd8:models/online_landau.$ext > runs/s36/parent/online_landau.$ext || exit 1
done
train() { $B train --config $D/finetune_$1.yaml --resume >> runs/s36/band_$1.log 2>&1; }
val_rows() {
  [ -f eval/s36/val14_visible_raw_$1/objects.csv ] ||
    scripts/eval_sets runs/s36/band_$1/model.pt $1 val || return 1
  cp eval/s36/val14_visible_raw_$1/objects.csv $D/rows/val14_visible_raw_$1.csv
}
train r_seed1 & train r_seed2 & wait
val_rows r_seed1 & val_rows r_seed2 & wait
