#!/bin/bash
# Session 35: the cluster path's parked memory (as kitti_replay.launch runs it on a bag whose
# world comes from OXTS) with a localiser's jitter on the world frame instead of an odometry's
# drift: each sweep's pose off by an independent Gaussian error (track-eval
# --odometry-position-jitter, --odometry-yaw-jitter; white per sweep, so harsher than a GNSS/INS
# filter's smooth output). Validation drives 2 and 5, the shipped cluster model, tracking in the
# fixed frame, parked cars remembered there. Records and tables in docs/results/s35/localiser/.
# Usage: localiser.sh LABEL POSITION_SIGMA_M YAW_SIGMA_DEG [POINTS]   (about 3 minutes on 2 cores)
# POINTS: remembered per track (default 2048, the replay's; 256: robot.launch's), compared with
# the exact world's records of the same model and memory (session 34's M0_val_*, session 33's
# clusters_val_*_k1).
set -e
cd "$(dirname "$0")/../../.."
T=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s35/localiser
label=$1 position=$2 yaw=$3 points=${4:-2048}
base=docs/results/s34/M0_val_2.csv,docs/results/s34/M0_val_5.csv
[ "$points" = 256 ] && base=docs/results/s33/clusters_val_2_k1.csv,docs/results/s33/clusters_val_5_k1.csv
mkdir -p $R
P="--boxes clusters --clutter --source all --split val --frames 50 --tracking-world-frame"
P="$P --fixed-frame --parked-only --max-accumulated $points"
P="$P --odometry-position-jitter $position --odometry-yaw-jitter $yaw"
for d in 2 5; do  # records already made are kept (rerun: the tables only)
  [ -f $R/${label}_$d.csv ] || OMP_WAIT_POLICY=PASSIVE $T track-eval --model models/online_landau_clusters.pt $P --seed $d \
    --records $R/${label}_$d.csv > $R/${label}_$d.json 2> $R/${label}_$d.log &
done
wait
{
  echo "# Session 35: the cluster path ($points points per track) with a localiser's jitter on the world frame: $label (sigma $position m east and north, $yaw degrees heading, per sweep)"
  echo; echo "## The published completion (accumulated): the jittered frame against the exact world with as many points ($base)"
  python3 scripts/track_gain.py --base $base \
    --new $R/${label}_2.csv,$R/${label}_5.csv --ages-may-differ
  echo; echo "## In the jittered frame: the parked cars' memory against the tracker's box alone"
  python3 scripts/track_gain.py $R/${label}_2.csv $R/${label}_5.csv --pair tracked_box,accumulated
} > $R/decision_$label.md
