#!/usr/bin/env bash
# Session 20: the cluster path (robot.launch's clusters model on the whole-vehicle boxes) scored
# against the true cars' visible surfaces, the held-out drives 3 and 4 (two runs side by side).
cd "$(dirname "$0")/../../.."
R=docs/results/s20
run() { local name=$1 seed=$2; OMP_WAIT_POLICY=PASSIVE build/devel/lib/lidar_completion/lidar_completion segment-eval --frames 40 --seed $seed --model models/online_landau_clusters.pt --complete-surface visible --records $R/records_$name.csv --threads 1 > $R/segment_eval_$name.json 2>/dev/null; echo "$name done $(date +%T)"; }
run ho3_clusters_visible 3 &
run ho4_clusters_visible 4; wait
