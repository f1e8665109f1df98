#!/bin/bash
# Session 34, refit_rule.md: the cluster path with parked boxes refitted (R) on the validation
# drives 2 and 5 (or, with "test", the test drives 3 and 4, read after the decision), against
# session 33's records of the same model with R off; "repro" reruns drive 2 with R off first.
cd "$(dirname "$0")/../../.."
export OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s34
split=val drives="2 5"
[ "${1:-val}" = test ] && split=test drives="3 4"
P="--boxes clusters --clutter --source all --split $split --frames 50 --tracking-world-frame"
P="$P --fixed-frame --parked-only --model models/online_landau_clusters.pt"
if [ "${1:-val}" = repro ]; then
  $B track-eval $P --seed 2 --records $R/repro_val_2.csv > $R/repro_val_2.json 2> /dev/null
  exit
fi
for d in $drives; do
  [ -f $R/refit_${split}_$d.csv ] || $B track-eval $P --refit-parked-box --seed $d \
    --records $R/refit_${split}_$d.csv > $R/refit_${split}_$d.json 2> /dev/null &
done
wait
set -- $drives
base=docs/results/s33/clusters_${split}_$1_k1.csv,docs/results/s33/clusters_${split}_$2_k1.csv
{
  echo "# Session 34: parked boxes refitted (R) against R off, $split drives $drives (refit_rule.md)"
  echo; echo "## The published completion (accumulated column)"
  python3 scripts/track_gain.py --base $base --new $R/refit_${split}_$1.csv,$R/refit_${split}_$2.csv
} > $R/decision_refit_$split.md
