#!/bin/bash
# Session 34, refit_rule.md's addendum: the cluster path with 2,048 remembered points per track
# (M0) and with parked boxes refitted too (M), on the test drives 3 and 4 (which decide), against
# session 33's records of the shipped cluster model (A). Usage: memory.sh [val|test] (default test).
cd "$(dirname "$0")/../../.."
export OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s34
split=test drives="3 4"
[ "${1:-test}" = val ] && split=val drives="2 5"
P="--boxes clusters --clutter --source all --split $split --frames 50 --tracking-world-frame"
P="$P --fixed-frame --parked-only --model models/online_landau_clusters.pt --max-accumulated 2048"
for c in M0 M; do
  extra=""
  [ $c = M ] && extra=--refit-parked-box
  for d in $drives; do
    [ -f $R/${c}_${split}_$d.csv ] || $B track-eval $P $extra --seed $d \
      --records $R/${c}_${split}_$d.csv > $R/${c}_${split}_$d.json 2> /dev/null &
  done
  wait
done
set -- $drives
a=docs/results/s33/clusters_${split}_$1_k1.csv,docs/results/s33/clusters_${split}_$2_k1.csv
m() { echo "$R/$1_${split}_$2.csv,$R/$1_${split}_$3.csv"; }
{
  echo "# Session 34: 2,048 remembered points (M0) and parked boxes refitted too (M), $split drives $drives (refit_rule.md's addendum)"
  echo; echo "## M0 against A (session 33's records), the published completion"
  python3 scripts/track_gain.py --base $a --new $(m M0 $1 $2)
  echo; echo "## M against A"
  python3 scripts/track_gain.py --base $a --new $(m M $1 $2)
  echo; echo "## M against M0"
  python3 scripts/track_gain.py --base $(m M0 $1 $2) --new $(m M $1 $2)
} > $R/decision_memory_$split.md
