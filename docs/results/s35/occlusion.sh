#!/bin/bash
# Session 35, candidate O (docs/results/s35/occlusion_rule.md): the cluster path as the replay
# runs it (tracking in the exact world, parked cars remembered there, 2,048 points per track),
# the shipped cluster model, on drives of one split. Records in docs/results/s35/occlusion/.
# Usage: occlusion.sh LABEL SPLIT "DRIVES" [FLAGS...]   e.g. occlusion.sh O val "2 5" --occlusion-aware-length
# (about 3 minutes for two drives on 2 cores; they run side by side)
set -e
cd "$(dirname "$0")/../../.."
T=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s35/occlusion
label=$1 split=$2 drives=$3
shift 3
mkdir -p $R
P="--boxes clusters --clutter --source all --split $split --frames 50 --tracking-world-frame"
P="$P --fixed-frame --parked-only --max-accumulated 2048 $*"
for d in $drives; do  # records already made are kept
  [ -f $R/${label}_${split}_$d.csv ] || OMP_WAIT_POLICY=PASSIVE $T track-eval --model models/online_landau_clusters.pt $P --seed $d \
    --records $R/${label}_${split}_$d.csv > $R/${label}_${split}_$d.json 2> $R/${label}_${split}_$d.log &
done
wait
