#!/usr/bin/env bash
# Reproduce with the CLI built at commit a33faa8 (along_sight_facing, default 0.5); the option
# was reverted in 076ce9a by its rule.
# Session 21: a short length along the line of sight grown away from the sensor (the default
# along_sight_facing 0.5) against the session-19 rule (--along-sight-facing 0), the shipped
# clusters model, against the visible surfaces; the validation drive decides (docs/DATA.md).
cd "$(dirname "$0")/../../../.."
export OMP_WAIT_POLICY=PASSIVE
TOOL=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s21/along_sight
run() {  # NAME SEED [options]
  local name=$1 seed=$2; shift 2
  "$TOOL" segment-eval --frames 40 --seed "$seed" --model models/online_landau_clusters.pt \
    --complete-surface visible --records "$R/records_$name.csv" --threads 1 "$@" \
    > "$R/segment_eval_$name.json" 2>/dev/null
}
run val_before 2 --split val --along-sight-facing 0 & run val_along 2 --split val; wait
run ho3_before 3 --along-sight-facing 0 & run ho3_along 3; wait
run ho4_before 4 --along-sight-facing 0 & run ho4_along 4; wait
for d in val ho3 ho4; do
  python3 scripts/box_cost.py $R/records_${d}_before.csv $R/records_${d}_along.csv
done
