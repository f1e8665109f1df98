#!/bin/bash
# Session 34: session 33's odometry drift measurement (README, track-eval --odometry-*) again
# with the 2,048 remembered points the cluster path keeps since this session. The replay's
# configuration (tracking in the fixed frame, parked cars remembered there, 2,048 points per
# track), validation drives 2 and 5, the shipped cluster model, with the
# exact world replaced by a drifting wheel odometry's estimate of it. Records and tables in
# docs/results/s34/odometry/.
# Usage: odometry.sh LABEL SCALE_ERROR YAW_DRIFT_DEG_S [POINTS]   (about 3 minutes on 2 cores)
# POINTS: remembered per track (default 2048; 256: session 33's setting, against its exact-world
# records of this model, docs/results/s33/clusters_val_*_k1.csv).
# Session 34 ran, as session 33 did: good 0.01 0.02, poor 0.03 0.2, bad 0.05 1.0, with 2048 and
# with 256 (labels good256, poor256, bad256).
set -e
cd "$(dirname "$0")/../../.."
T=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s34/odometry
label=$1 scale=$2 yaw=$3 points=${4:-2048}
base=docs/results/s34/M0_val_2.csv,docs/results/s34/M0_val_5.csv
[ "$points" = 256 ] && base=docs/results/s33/clusters_val_2_k1.csv,docs/results/s33/clusters_val_5_k1.csv
mkdir -p $R
P="--boxes clusters --clutter --source all --split val --frames 50 --tracking-world-frame"
P="$P --fixed-frame --parked-only --max-accumulated $points --odometry-scale-error $scale --odometry-yaw-drift $yaw"
for d in 2 5; do  # records already made are kept (rerun: the tables only)
  [ -f $R/${label}_$d.csv ] || OMP_WAIT_POLICY=PASSIVE $T track-eval --model models/online_landau_clusters.pt $P --seed $d \
    --records $R/${label}_$d.csv > $R/${label}_$d.json 2> /dev/null &
done
wait
{
  echo "# Session 34: the cluster path ($points points per track) in a drifting odometry frame: $label (scale error $scale, heading drift $yaw degrees/s)"
  echo; echo "## The published completion (accumulated): the drifting frame against the exact world with as many points ($base)"
  python3 scripts/track_gain.py --base $base \
    --new $R/${label}_2.csv,$R/${label}_5.csv --ages-may-differ
  echo; echo "## In the drifting frame: the parked cars' memory against the tracker's box alone"
  python3 scripts/track_gain.py $R/${label}_2.csv $R/${label}_5.csv --pair tracked_box,accumulated
} > $R/decision_$label.md
