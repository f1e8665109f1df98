#!/bin/bash
# Session 31: the commands behind every file of docs/results/s31 (run from the repository root
# with the tool built). Not a test.
set -e
T=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s31
# Data (5 and 2 minutes): the shipped model's training set and the 14 validation meshes.
docs/results/s28/data_ufo.sh
$T dataset --out data/cars_val14 --source all --split val --views-per-mesh 64 --seed 1
# The rule's four fine-tunes (about 30 minutes), then its measures and tables (about 15).
docs/results/s31/chain.sh
docs/results/s31/evals.sh val
# The identity check of the track accumulator: steady boxes (the same records as session 30's)
# and boxes flipped end for end in 10% of the sweeps, with the check and without its heading
# test (--max-heading-change 180).
M=models/online_landau.pt
I=$R/identity
$T track-eval --model $M --source all --split val --frames 50 --seed 2 --records $I/val_2_check.csv > $I/val_2_check.json
for S in 2 5; do
  sfx=$([ $S = 2 ] && echo "" || echo _$S)
  $T track-eval --model $M --source all --split val --frames 50 --seed $S --box-flip-probability 0.1 \
    --records $I/flip01$sfx.csv > $I/flip01$sfx.json
  $T track-eval --model $M --source all --split val --frames 50 --seed $S --box-flip-probability 0.1 \
    --max-heading-change 180 --records $I/flip01_nocheck$sfx.csv > $I/flip01_nocheck$sfx.json
done
scripts/track_gain.py --base $I/flip01_nocheck.csv,$I/flip01_nocheck_5.csv --new $I/flip01.csv,$I/flip01_5.csv > $I/flip_check_gain.md
scripts/track_gain.py $I/flip01.csv $I/flip01_5.csv > $I/flip_with_check.md
scripts/track_gain.py $I/flip01_nocheck.csv $I/flip01_nocheck_5.csv > $I/flip_without_check.md
# The jitter gate on validation drive 2 and test drive 3, with it (the default) and without it
# (--max-box-jitter 0 --max-box-jitter-deg 0); validation 2 at 5 cm / 1 degree without it is
# session 30's docs/results/s30/register/r_j0.05_1.csv (copied; the 10 cm / 2 degrees rerun
# without the gate was the same bit for bit as session 30's r_j0.1_2.csv).
J=$R/jitter
OFF="--max-box-jitter 0 --max-box-jitter-deg 0"
run() { local name=$1; shift; $T track-eval --model $M --frames 50 "$@" --records $J/$name.csv > $J/$name.json; }
run val2_j0_0_gate --source all --split val --seed 2
run val2_j0.05_1_gate --source all --split val --seed 2 --box-jitter-center 0.05 --box-jitter-yaw 1
for j in "0.1 2" "0.25 5"; do
  set -- $j
  run val2_j$1_$2_gate --source all --split val --seed 2 --box-jitter-center $1 --box-jitter-yaw $2
  run val2_j$1_$2_nogate --source all --split val --seed 2 --box-jitter-center $1 --box-jitter-yaw $2 $OFF
done
for j in "0.05 1" "0.1 2"; do
  set -- $j
  run test3_j$1_$2_gate --split test --seed 3 --box-jitter-center $1 --box-jitter-yaw $2
  run test3_j$1_$2_nogate --split test --seed 3 --box-jitter-center $1 --box-jitter-yaw $2 $OFF
done
for n in val2_j0.05_1 val2_j0.1_2 val2_j0.25_5 test3_j0.05_1 test3_j0.1_2; do
  { scripts/track_gain.py $J/${n}_nogate.csv; scripts/track_gain.py $J/${n}_gate.csv
    scripts/track_gain.py --base $J/${n}_nogate.csv --new $J/${n}_gate.csv; } > $J/$n.md
done
# The identity check on test drive 3 (10% of the boxes flipped), read after the validation drives.
I=$R/identity
$T track-eval --model $M --split test --frames 50 --seed 3 --box-flip-probability 0.1 --records $I/test3_flip01.csv > $I/test3_flip01.json
$T track-eval --model $M --split test --frames 50 --seed 3 --box-flip-probability 0.1 --max-heading-change 180 --records $I/test3_flip01_nocheck.csv > $I/test3_flip01_nocheck.json
{ scripts/track_gain.py $I/test3_flip01_nocheck.csv; scripts/track_gain.py $I/test3_flip01.csv
  scripts/track_gain.py --base $I/test3_flip01_nocheck.csv --new $I/test3_flip01.csv; } > $I/test3_flip.md
