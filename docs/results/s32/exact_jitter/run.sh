#!/bin/bash
# Session 32, exploratory: the track crop path (true boxes) with 10 cm / 2 degree independent box
# jitter per sweep, accumulated by the boxes (today) or with parked tracks in the world frame
# (--fixed-frame), validation drive 2; the shipped model. About 2 minutes on 2 cores.
set -e
cd "$(dirname "$0")/../../../.."
T=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s32/exact_jitter
J="--box-jitter-center 0.1 --box-jitter-yaw 2"
run() { OMP_WAIT_POLICY=PASSIVE $T track-eval --model models/online_landau.pt --source all --split val \
  --frames 50 --seed 2 $J --records $R/$1.csv "${@:2}" > $R/$1.json 2> /dev/null; }
run boxes & run fixed --fixed-frame; wait
{
  echo "# Exact boxes with 10 cm / 2 degree jitter, validation drive 2"
  echo; echo "## By the boxes: accumulated against the sweep alone"; python3 scripts/track_gain.py $R/boxes.csv
  echo; echo "## Parked tracks in the world frame: accumulated against the sweep alone"; python3 scripts/track_gain.py $R/fixed.csv
  echo; echo "## Accumulated: the world frame (B) against the boxes (A)"
  python3 scripts/track_gain.py --base $R/boxes.csv --new $R/fixed.csv
} > $R/compare.md
