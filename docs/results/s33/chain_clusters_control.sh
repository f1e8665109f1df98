#!/bin/bash
# Session 33: clusters_rule.md's addendum: data/cars_splice if missing (3-4 minutes), the two
# control fine-tunes side by side at one thread each (resumable: rerun it), their validation
# drives, and the attribution tables.
cd "$(dirname "$0")/../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s33
# The control starts from session 22's weights, as K did (models/ now holds K1).
mkdir -p runs/s33/clusters_s22
for f in pt yaml; do
  [ -f runs/s33/clusters_s22/online_landau_clusters.$f ] || git show \
    c791db2:models/online_landau_clusters.$f > runs/s33/clusters_s22/online_landau_clusters.$f
done
[ -f data/cars_splice/index.json ] || $B dataset --out data/cars_splice --views-per-mesh 64 \
  --variants-per-mesh 31 --views-per-variant 16 --seed 1 --threads 2 --aug-splice 0.5 \
  > runs/s33/dataset_splice.log 2>&1 || exit 1
for s in 1 2; do
  $B train --config $R/finetune_clusters_control_seed$s.yaml --resume \
    >> runs/s33/train_clusters_control_seed$s.log 2>&1 &
done
wait
P="--boxes clusters --clutter --source all --split val --frames 50 --tracking-world-frame"
P="$P --fixed-frame --parked-only"
for s in 1 2; do
  for d in 2 5; do
    [ -f $R/clusters_val_${d}_c$s.csv ] || $B track-eval \
      --model runs/s33/finetune_clusters_control_seed$s/model.pt $P --seed $d \
      --records $R/clusters_val_${d}_c$s.csv > $R/clusters_val_${d}_c$s.json 2> /dev/null &
  done
  wait
done
V() { echo "$R/clusters_val_2_$1.csv,$R/clusters_val_5_$1.csv"; }
{
  echo "# Session 33, clusters_rule.md's addendum: the new cars' share (K against the control C)"
  python3 scripts/track_gain.py --base $(V c1) --base $(V c2) --new $(V k1) --new $(V k2)
  echo; echo "# The averaging's share (C against session 22's model)"
  python3 scripts/track_gain.py --base docs/results/s32/parked_2.csv,docs/results/s32/parked_5.csv \
    --new $(V c1) --new $(V c2)
} > $R/decision_clusters_control.md
