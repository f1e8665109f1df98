#!/usr/bin/env bash
# Reproduce with the CLI built at commit a50c8dd (where hidden_end_window defaults to 1.0); the
# option was reverted in 076ce9a by its rule.
# Session 21: growing a short flank from its unhidden end (the default hidden_end_window 1.0 m)
# against about its middle (--hidden-end-window 0), the shipped clusters model, against the
# visible surfaces; the validation drive decides (docs/DATA.md), the held-out drives reported.
cd "$(dirname "$0")/../../../.."
export OMP_WAIT_POLICY=PASSIVE
TOOL=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s21/hidden_end
run() {  # NAME SEED [options]
  local name=$1 seed=$2; shift 2
  "$TOOL" segment-eval --frames 40 --seed "$seed" --model models/online_landau_clusters.pt \
    --complete-surface visible --records "$R/records_$name.csv" --threads 1 "$@" \
    > "$R/segment_eval_$name.json" 2>/dev/null
}
run val_middle 2 --split val --hidden-end-window 0 & run val_hidden 2 --split val; wait
run ho3_middle 3 --hidden-end-window 0 & run ho3_hidden 3; wait
run ho4_middle 4 --hidden-end-window 0 & run ho4_hidden 4; wait
for d in val ho3 ho4; do
  python3 scripts/box_cost.py $R/records_${d}_middle.csv $R/records_${d}_hidden.csv
done
