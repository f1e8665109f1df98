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
