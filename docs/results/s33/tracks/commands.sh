#!/bin/bash
# Session 33: the track crop path (true boxes, the node's accumulation defaults) with the new
# single-view model against session 28's, read after trigger_rule.md's decision. Validation
# drives 2 and 5 against session 31's records of session 28's model; test drives 3 and 4 with
# both models (session 28's from git: its records equal session 30's bit for bit).
cd "$(dirname "$0")/../../../.."
T=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s33/tracks
mkdir -p /tmp/s28m
for f in pt yaml; do git show c791db2:models/online_landau.$f > /tmp/s28m/online_landau.$f; done
for S in 2 5; do $T track-eval --model models/online_landau.pt --source all --split val --frames 50 \
  --seed $S --records $R/val_${S}_t1.csv > $R/val_${S}_t1.json 2> /dev/null; done
for S in 3 4; do
  $T track-eval --model /tmp/s28m/online_landau.pt --split test --frames 50 --seed $S \
    --records $R/test_${S}_s28.csv > $R/test_${S}_s28.json 2> /dev/null
  $T track-eval --model models/online_landau.pt --split test --frames 50 --seed $S \
    --records $R/test_${S}_t1.csv > $R/test_${S}_t1.json 2> /dev/null
done
G() { python3 scripts/track_gain.py "$@"; }
V="--base docs/results/s31/val_2_shipped.csv,docs/results/s31/val_5_shipped.csv --new $R/val_2_t1.csv,$R/val_5_t1.csv"
{ G $V; G $V --column single; } > $R/decision_val.md
X="--base $R/test_3_s28.csv,$R/test_4_s28.csv --new $R/test_3_t1.csv,$R/test_4_t1.csv"
{ G $X; G $X --column single; } > $R/after_test.md
