#!/bin/bash
# Session 33: how much odometry drift the cluster path's fixed frame takes (README, track-eval
# --odometry-*). The replay's configuration (tracking in the fixed frame, parked cars remembered
# there), validation drives 2 and 5, the shipped cluster model, with the exact world replaced by
# a drifting wheel odometry's estimate of it. Records and tables in docs/results/s33/odometry/.
# Usage: odometry.sh LABEL SCALE_ERROR YAW_DRIFT_DEG_S   (about 3 minutes on 2 cores)
# Session 33 ran: good 0.01 0.02, poor 0.03 0.2, bad 0.05 1.0.
set -e
cd "$(dirname "$0")/../../.."
T=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s33/odometry
label=$1 scale=$2 yaw=$3
P="--boxes clusters --clutter --source all --split val --frames 50 --tracking-world-frame"
P="$P --fixed-frame --parked-only --odometry-scale-error $scale --odometry-yaw-drift $yaw"
for d in 2 5; do  # records already made are kept (rerun: the tables only)
  [ -f $R/${label}_$d.csv ] || OMP_WAIT_POLICY=PASSIVE $T track-eval --model models/online_landau_clusters.pt $P --seed $d \
    --records $R/${label}_$d.csv > $R/${label}_$d.json 2> /dev/null &
done
wait
{
  echo "# Session 33: the cluster path in a drifting odometry frame: $label (scale error $scale, heading drift $yaw degrees/s)"
  echo; echo "## The published completion (accumulated): the drifting frame against the exact world (session 32's records)"
  python3 scripts/track_gain.py --base docs/results/s32/parked_2.csv,docs/results/s32/parked_5.csv \
    --new $R/${label}_2.csv,$R/${label}_5.csv --ages-may-differ
  echo; echo "## In the drifting frame: the parked cars' memory against the tracker's box alone"
  python3 scripts/track_gain.py $R/${label}_2.csv $R/${label}_5.csv --pair tracked_box,accumulated
} > $R/decision_$label.md
