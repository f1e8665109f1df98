#!/bin/bash
# Session 36: candidate P of rule.md (both seeds) and seed 1's control rerun, one thread each,
# then the validation rows; resumable: rerun it. The rule's tables: decide.sh.
cd "$(dirname "$0")/../../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE THREADS=1 EVAL_ROOT=eval/s36
B=build/devel/lib/lidar_completion/lidar_completion
D=docs/results/s36/band_from_parent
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
train p_seed1 & train c_seed1 & wait
if cmp -s runs/s36/band_c_seed1/model.pt models/online_landau.pt; then
  echo "control seed 1 rerun: bit-identical to the shipped model" | tee $D/reproduction.txt
  train p_seed2 & val_rows p_seed1 & wait
  val_rows p_seed2
else
  echo "control seed 1 rerun: differs from the shipped model; controls rerun" | tee $D/reproduction.txt
  train p_seed2 & train c_seed2 & wait
  for r in p_seed1 c_seed1 p_seed2 c_seed2; do val_rows $r; done
fi
