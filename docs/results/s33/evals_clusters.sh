#!/bin/bash
# Session 33: clusters_rule.md's validation drives for both fine-tunes (two at a time), then the
# decision tables; with "test", the test drives 3 and 4 read after the decision (against the
# shipped cluster model's records there, session 32's docs/results/s32/parked_{3,4}.csv).
cd "$(dirname "$0")/../../.."
export OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s33
split=val drives="2 5"
[ "${1:-val}" = test ] && split=test drives="3 4"
P="--boxes clusters --clutter --source all --split $split --frames 50 --tracking-world-frame"
P="$P --fixed-frame --parked-only"
for s in 1 2; do
  for d in $drives; do
    [ -f $R/clusters_${split}_${d}_k$s.csv ] || $B track-eval \
      --model runs/s33/finetune_clusters_seed$s/model.pt $P --seed $d \
      --records $R/clusters_${split}_${d}_k$s.csv > $R/clusters_${split}_${d}_k$s.json 2> /dev/null &
  done
  wait
done
set -- $drives
base=docs/results/s32/parked_$1.csv,docs/results/s32/parked_$2.csv
k() { echo "$R/clusters_${split}_$1_k$3.csv,$R/clusters_${split}_$2_k$3.csv"; }
{
  echo "# Session 33: the cluster model's fine-tunes K1, K2 against the shipped cluster model, $split drives $drives (clusters_rule.md)"
  echo; echo "## The published completion (accumulated column)"
  python3 scripts/track_gain.py --base $base --new $(k $1 $2 1) --new $(k $1 $2 2)
  echo; echo "## The sweep alone from the segmenter's box (single column)"
  python3 scripts/track_gain.py --base $base --new $(k $1 $2 1) --new $(k $1 $2 2) --column single
  for s in 1 2; do
    echo; echo "## K$s alone, accumulated"
    python3 scripts/track_gain.py --base $base --new $(k $1 $2 $s) | sed -n 3,5p
  done
} > $R/decision_clusters_$split.md
