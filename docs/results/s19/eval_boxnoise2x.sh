#!/usr/bin/env bash
# Session 19: the box noise twice as wide (config/train/seeds512_splice_landau_boxnoise2x_bf16.yaml,
# scripts/long_run) against models/online_landau_clusters.pt on the cluster path (the final
# whole-vehicle boxes): the validation drive decides (docs/RESULTS.md), the held-out drives are
# reported.
cd "$(dirname "$0")/../../.."
TOOL=build/devel/lib/lidar_completion/lidar_completion
NEW=runs/seeds512_splice_landau_boxnoise2x_bf16_seed1/model.pt
R=docs/results/s19
run() {  # NAME SEED [options]
  local name=$1 seed=$2; shift 2
  OMP_WAIT_POLICY=PASSIVE "$TOOL" segment-eval --frames 40 --seed "$seed" --model "$NEW" \
    --records "$R/records_$name.csv" --threads 1 "$@" > /dev/null
}
run val_boxnoise2x 2 --split val &
run ho3_boxnoise2x 3
wait
run ho4_boxnoise2x 4
python3 scripts/box_cost.py $R/records_val_boxnoise.csv $R/records_val_boxnoise2x.csv
for seed in 3 4; do
  python3 scripts/box_cost.py $R/records_ho${seed}_boxnoise.csv $R/records_ho${seed}_boxnoise2x.csv
done
