#!/usr/bin/env bash
# Session 19, final boxes (the margins for the extremes a scan misses, 0.08 m / 0.045 m): the
# records docs/DATA.md and docs/RESULTS.md report (two runs at a time, 1 thread each).
cd "$(dirname "$0")/../../.."
R=docs/results/s19
NEW=runs/seeds512_splice_landau_boxnoise_bf16_seed1/model.pt
run() { local name=$1 seed=$2 model=$3; shift 3; OMP_WAIT_POLICY=PASSIVE build/devel/lib/lidar_completion/lidar_completion segment-eval --frames 40 --seed $seed --model $model --records $R/records_$name.csv --threads 1 "$@" > /dev/null 2>&1; echo "$name done $(date +%T)"; }
run tr_margin_half 2 models/online_landau.pt --split train &
run val_shipped 2 models/online_landau.pt --split val; wait
run val_boxnoise 2 $NEW --split val &
run ho3_vehicle 3 models/online_landau.pt; wait
run ho4_vehicle 4 models/online_landau.pt &
run ho3_boxnoise 3 $NEW; wait
run ho4_boxnoise 4 $NEW &
run ho3_vehicle_nomirror 3 models/online_landau.pt --surface-mirror false; wait
run ho4_vehicle_nomirror 4 models/online_landau.pt --surface-mirror false
echo all done
