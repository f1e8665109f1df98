#!/usr/bin/env bash
# Session 19: what the cluster segmenter's boxes cost the completion (docs/DATA.md, "What the
# cluster boxes cost the completion"). 40 sweeps per drive, 1 thread, the shipped model with the
# node's default surface projection; records_<name>.csv here, paired by scripts/box_cost.py.
cd "$(dirname "$0")/../../.."
TOOL=build/devel/lib/lidar_completion/lidar_completion
run() {  # NAME SEED [options]
  local name=$1 seed=$2; shift 2
  OMP_WAIT_POLICY=PASSIVE "$TOOL" segment-eval --frames 40 --seed "$seed" \
    --model models/online_landau.pt --records "docs/results/s19/records_$name.csv" --threads 1 "$@"
}
# Tuning: drive seed 2 past the 33 training meshes (the unseen cars' sizes not looked at).
run tr_tight 2 --split train --no-vehicle-boxes
run tr_base 2 --split train --prior-length 4.7
run tr_pl44 2 --split train --prior-length 4.4
run tr_pl41 2 --split train --prior-length 4.1
# Held out: drives 3 and 4 past the 9 unseen test meshes, with the defaults (prior length 4.4).
for seed in 3 4; do
  run ho${seed}_vehicle $seed
  run ho${seed}_tight $seed --no-vehicle-boxes
  run ho${seed}_vehicle_nomirror $seed --surface-mirror false
done
for seed in 3 4; do
  python3 scripts/box_cost.py docs/results/s19/records_ho${seed}_tight.csv \
    docs/results/s19/records_ho${seed}_vehicle.csv
  python3 scripts/box_cost.py docs/results/s19/records_ho${seed}_vehicle.csv
  python3 scripts/box_cost.py docs/results/s19/records_ho${seed}_vehicle_nomirror.csv \
    docs/results/s19/records_ho${seed}_vehicle.csv
done
