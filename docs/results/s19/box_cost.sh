#!/usr/bin/env bash
# Session 19: what the cluster segmenter's boxes cost the completion (docs/DATA.md, "What the
# cluster boxes cost the completion"): the first runs, before the seen-extent margins (so with
# both margins 0 here). The held-out runs' records were later remade with the final boxes by
# box_cost_final.sh (the committed records_ho*.csv); these write records_nomargin_ho*.csv. The
# tuning drive's margin runs: records_tr_mfull (--seen-length-margin 0.15 --seen-width-margin
# 0.09), records_tr_mlen (0.15 and 0) and records_tr_margin_half (the defaults, 0.08 and 0.045). 40 sweeps per drive, 1 thread, the shipped model with the
# node's default surface projection; records_<name>.csv here, paired by scripts/box_cost.py.
cd "$(dirname "$0")/../../.."
TOOL=build/devel/lib/lidar_completion/lidar_completion
run() {  # NAME SEED [options]
  local name=$1 seed=$2; shift 2
  OMP_WAIT_POLICY=PASSIVE "$TOOL" segment-eval --frames 40 --seed "$seed" \
    --model models/online_landau.pt --records "docs/results/s19/records_$name.csv" --threads 1 \
    --seen-length-margin 0 --seen-width-margin 0 "$@"
}
# Tuning: drive seed 2 past the 33 training meshes (the unseen cars' sizes not looked at).
run tr_tight 2 --split train --no-vehicle-boxes
run tr_base 2 --split train --prior-length 4.7
run tr_pl44 2 --split train --prior-length 4.4
run tr_pl41 2 --split train --prior-length 4.1
# Held out: drives 3 and 4 past the 9 unseen test meshes, with the defaults (prior length 4.4).
for seed in 3 4; do
  run nomargin_ho${seed}_vehicle $seed
  run ho${seed}_tight $seed --no-vehicle-boxes  # the margins do not touch the smallest boxes
  run nomargin_ho${seed}_vehicle_nomirror $seed --surface-mirror false
done
for seed in 3 4; do
  python3 scripts/box_cost.py docs/results/s19/records_ho${seed}_tight.csv \
    docs/results/s19/records_nomargin_ho${seed}_vehicle.csv
done
