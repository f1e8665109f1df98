#!/bin/bash
# Session 33: the two fine-tunes of clusters_rule.md side by side at one thread each (after
# chain_tr.sh's training has finished), then the rule's validation drives; resumable: rerun it.
cd "$(dirname "$0")/../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s33
until [ -f runs/s33/finetune_tr_seed1/model.pt ] && [ -f runs/s33/finetune_tr_seed2/model.pt ]; do
  sleep 20
done
for s in 1 2; do
  $B train --config $R/finetune_clusters_seed$s.yaml --resume >> runs/s33/train_clusters_seed$s.log 2>&1 &
done
wait
P="--boxes clusters --clutter --source all --split val --frames 50 --tracking-world-frame"
P="$P --fixed-frame --parked-only"
for s in 1 2; do
  for d in 2 5; do
    [ -f $R/clusters_val_${d}_k$s.csv ] || $B track-eval --model runs/s33/finetune_clusters_seed$s/model.pt \
      $P --seed $d --records $R/clusters_val_${d}_k$s.csv > $R/clusters_val_${d}_k$s.json 2> /dev/null
  done
done
python3 scripts/track_gain.py --base docs/results/s32/parked_2.csv,docs/results/s32/parked_5.csv \
  --new $R/clusters_val_2_k1.csv,$R/clusters_val_5_k1.csv \
  --new $R/clusters_val_2_k2.csv,$R/clusters_val_5_k2.csv > $R/decision_clusters_val.md
python3 scripts/track_gain.py --base docs/results/s32/parked_2.csv,docs/results/s32/parked_5.csv \
  --new $R/clusters_val_2_k1.csv,$R/clusters_val_5_k1.csv \
  --new $R/clusters_val_2_k2.csv,$R/clusters_val_5_k2.csv --column single >> $R/decision_clusters_val.md
