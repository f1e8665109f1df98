#!/bin/bash
# Session 32: the track crop path with and without a fixed frame (rule.md here). About 6 minutes
# on 2 cores. Usage: run.sh [val|test]
set -e
cd "$(dirname "$0")/../../../.."
T=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s32/tracks_fixed
J="--box-jitter-center 0.1 --box-jitter-yaw 2"
run() { local name=$1 seed=$2 split=$3; shift 3
  OMP_WAIT_POLICY=PASSIVE $T track-eval --model models/online_landau.pt --source all --split $split \
    --frames 50 --seed $seed --records $R/$name.csv "$@" > $R/$name.json 2> /dev/null; }
G() { python3 scripts/track_gain.py "$@"; }
if [ "${1:-val}" = val ]; then
  for S in 2 5; do
    run steady_boxes_$S $S val & run steady_fixed_$S $S val --fixed-frame; wait
    run jitter_boxes_$S $S val $J & run jitter_fixed_$S $S val $J --fixed-frame; wait
  done
  V() { echo "$R/$1_2.csv,$R/$1_5.csv"; }
  { echo "# Validation drives 2 and 5: accumulated, the fixed frame (B) against the boxes (A)"
    echo; echo "## (i) true boxes"; G --base $(V steady_boxes) --new $(V steady_fixed)
    echo; echo "## (ii) 10 cm / 2 degree jitter"; G --base $(V jitter_boxes) --new $(V jitter_fixed)
  } > $R/decision_val.md
else
  run steady_boxes_3 3 test & run steady_fixed_3 3 test --fixed-frame; wait
  run jitter_boxes_3 3 test $J & run jitter_fixed_3 3 test $J --fixed-frame; wait
  { echo "# Test drive 3 (read after): accumulated, the fixed frame (B) against the boxes (A)"
    echo; echo "## (i) true boxes"; G --base $R/steady_boxes_3.csv --new $R/steady_fixed_3.csv
    echo; echo "## (ii) 10 cm / 2 degree jitter"; G --base $R/jitter_boxes_3.csv --new $R/jitter_fixed_3.csv
  } > $R/decision_test.md
fi
