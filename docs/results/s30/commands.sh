#!/bin/bash
# Session 30: the commands behind every file of docs/results/s30 (run from the repository root
# with the tool built; each track-eval run takes 1.5-2.5 minutes on 2 cores). Not a test.
set -e
T=build/devel/lib/lidar_completion/lidar_completion
M=models/online_landau.pt
R=docs/results/s30
VAL="--source all --split val --frames 50"
TEST="--split test --frames 50"
RULE="--voxel 0.05 --max-accumulated 4096"  # the rule's settings (the defaults were 0.15 / 256 later)

# The decision (the rule's settings) and the test drives read after it.
for S in 2 5; do $T track-eval --model $M $VAL --seed $S $RULE --records $R/val_$S.csv > $R/val_$S.json; done
for S in 3 4; do $T track-eval --model $M $TEST --seed $S $RULE --records $R/test_$S.csv > $R/test_$S.json; done
scripts/track_gain.py $R/val_2.csv $R/val_5.csv > $R/decision_val.md
scripts/track_gain.py $R/test_3.csv $R/test_4.csv > $R/after_test.md

# Exploratory settings and box jitter on validation drive 2 (the rule's settings otherwise).
$T track-eval --model $M $VAL --seed 2 $RULE --records $R/x_default.csv > $R/x_default.json
$T track-eval --model $M $VAL --seed 2 --voxel 0.1 --max-accumulated 1024 --records $R/x_v01_1024.csv > $R/x_v01_1024.json
$T track-eval --model $M $VAL --seed 2 $RULE --window 1 --records $R/x_w1.csv > $R/x_w1.json
$T track-eval --model $M $VAL --seed 2 $RULE --window 6 --records $R/x_w6.csv > $R/x_w6.json
$T track-eval --model $M $VAL --seed 2 $RULE --box-jitter-center 0.05 --box-jitter-yaw 1 --records $R/x_j005_1.csv > $R/x_j005_1.json
$T track-eval --model $M $VAL --seed 2 $RULE --box-jitter-center 0.1 --box-jitter-yaw 2 --records $R/x_j01_2.csv > $R/x_j01_2.json
$T track-eval --model $M $VAL --seed 2 $RULE --box-jitter-center 0.25 --box-jitter-yaw 5 --records $R/x_j025_5.csv > $R/x_j025_5.json

# The replays that set the defaults (docs/BENCHMARKS.md, "Track accumulation"); results in
# build/bench/replay_<TAG>1x.json.
MIN_POINTS=50 PROBE=0 TAG=noacc_ TRACK_ACCUMULATION=false scripts/bench_replay 1
MIN_POINTS=50 PROBE=0 TAG=acc_ ACCUMULATION_VOXEL=0.05 ACCUMULATION_MAX_POINTS=4096 scripts/bench_replay 1
for cfg in "0.1 1024" "0.1 512" "0.15 256"; do
  set -- $cfg
  MIN_POINTS=50 PROBE=0 TAG=acc_v$1_m$2_ ACCUMULATION_VOXEL=$1 ACCUMULATION_MAX_POINTS=$2 scripts/bench_replay 1
done

# The cheaper settings on the validation drives (the addendum's decision) and the test drives.
for S in 2 5; do
  $T track-eval --model $M $VAL --seed $S --records $R/val_${S}_v0.15_m256.csv > $R/val_${S}_v0.15_m256.json
  $T track-eval --model $M $VAL --seed $S --voxel 0.1 --max-accumulated 512 --records $R/val_${S}_v0.1_m512.csv > $R/val_${S}_v0.1_m512.json
done
scripts/track_gain.py $R/val_2_v0.15_m256.csv $R/val_5_v0.15_m256.csv > $R/decision_val_v0.15_m256.md
for S in 3 4; do $T track-eval --model $M $TEST --seed $S --records $R/test_${S}_v0.15_m256.csv > $R/test_${S}_v0.15_m256.json; done
scripts/track_gain.py $R/test_3_v0.15_m256.csv $R/test_4_v0.15_m256.csv > $R/after_test_v0.15_m256.md

# Pictures (tracks at their 30th sweep on test drive 3).
D=$(mktemp -d)
$T track-eval --model $M $TEST --seed 3 $RULE --dump $D/rule --dump-age 30 --records $R/dump3.csv > /dev/null
$T track-eval --model $M $TEST --seed 3 --dump $D/default --dump-age 30 --records $R/dump3_default.csv > /dev/null
$R/track_picture.py $D/rule 30 --records $R/dump3.csv --out $R/track_views.png
$R/track_picture.py $D/default 30 --records $R/dump3_default.csv --out $R/track_views_default.png

# The defaults under jitter, with and without the registration tried in commit 7da92f4 (its
# --register flag exists only there): docs/results/s30/register/r_j<m>_<deg>[_reg].csv.
for j in "0 0" "0.05 1" "0.1 2"; do
  set -- $j
  $T track-eval --model $M $VAL --seed 2 --box-jitter-center $1 --box-jitter-yaw $2 --records $R/register/r_j$1_$2.csv > $R/register/r_j$1_$2.json
done
