#!/usr/bin/env bash
# Session 19: the box-noise model (config/train/seeds512_splice_landau_boxnoise_bf16.yaml, trained
# by scripts/long_run, which also writes its protocol and all-test evaluations) against the
# shipped model: the validation split with exact boxes (the network's own points), and the
# cluster path (whole-vehicle boxes) on the validation drive and the two held-out drives. First
# run before the boxes' seen-extent margins (segment-eval --seen-length-margin 0
# --seen-width-margin 0: the deciding row of docs/RESULTS.md, 25.28 -> 21.69); the committed
# records are from the final boxes (box_cost_final.sh).
cd "$(dirname "$0")/../../.."
TOOL=build/devel/lib/lidar_completion/lidar_completion
NEW=runs/seeds512_splice_landau_boxnoise_bf16_seed1/model.pt
"$TOOL" eval --model "$NEW" --data data/cars --split val --surface-projection 0 \
  --out eval/val_boxnoise --threads 1 > /dev/null
python3 scripts/paired_stats.py eval/val_shipped eval/val_boxnoise --metric cd_l1_x1e3 --metric f1
run() {  # NAME SEED MODEL [options]
  local name=$1 seed=$2 model=$3; shift 3
  OMP_WAIT_POLICY=PASSIVE "$TOOL" segment-eval --frames 40 --seed "$seed" --model "$model" \
    --records "docs/results/s19/records_$name.csv" --threads 1 "$@" > /dev/null
}
run val_shipped 2 models/online_landau.pt --split val
run val_boxnoise 2 "$NEW" --split val
python3 scripts/box_cost.py docs/results/s19/records_val_shipped.csv \
  docs/results/s19/records_val_boxnoise.csv
for seed in 3 4; do
  run ho${seed}_boxnoise $seed "$NEW"
  python3 scripts/box_cost.py docs/results/s19/records_ho${seed}_vehicle.csv \
    docs/results/s19/records_ho${seed}_boxnoise.csv
  python3 scripts/box_cost.py docs/results/s19/records_ho${seed}_boxnoise.csv
done
