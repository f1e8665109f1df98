#!/usr/bin/env bash
# Session 23: the heading fitted to the lowest share of a cluster's height (heading_band) on the
# four drives past the 14 validation meshes (seeds 7-10) and the two held-out drives past the
# test meshes (seeds 3, 4; run with HELD_OUT=1 after the choice). Two runs side by side;
# resumable. Rule: docs/results/s23/heading_band_rule.md.
cd "$(dirname "$0")/../../.."
export OMP_WAIT_POLICY=PASSIVE
TOOL=build/devel/lib/lidar_completion/lidar_completion
R=runs/s23/heading
mkdir -p $R
run() {  # BAND SEED SPLIT_ARGS...
  local band=$1 seed=$2 name="h${1}_s${2}"
  shift 2
  [ -s "$R/records_$name.csv" ] && return 0
  "$TOOL" segment-eval --frames 40 --seed "$seed" --model models/online_landau_clusters.pt \
    --heading-band "$band" --complete-surface visible --records "$R/records_$name.csv.part" \
    --threads 1 "$@" > "$R/segment_eval_$name.json" 2>/dev/null &&
    mv "$R/records_$name.csv.part" "$R/records_$name.csv"
  echo "$name done $(date +%T)"
}
pool() {  # BAND SEEDS... -> $R/pooled_h<band>_<seeds>.csv
  local band=$1 out="$R/pooled_h$1_$(echo "${@:2}" | tr ' ' '_').csv"
  shift
  head -1 "$R/records_h${band}_s$1.csv" > "$out"
  for seed in "$@"; do tail -n +2 "$R/records_h${band}_s$seed.csv" >> "$out"; done
}
if [ -z "$HELD_OUT" ]; then
  for band in 1 0.5 0.7; do
    run $band 7 --source all --split val & run $band 8 --source all --split val; wait
    run $band 9 --source all --split val & run $band 10 --source all --split val; wait
    pool $band 7 8 9 10
  done
  for band in 0.5 0.7; do python3 scripts/box_cost.py $R/pooled_h1_7_8_9_10.csv $R/pooled_h${band}_7_8_9_10.csv; done
else
  for band in 1 ${BAND:?BAND=the chosen band}; do run $band 3 & run $band 4; wait; done
  for seed in 3 4; do python3 scripts/box_cost.py $R/records_h1_s$seed.csv $R/records_h${BAND}_s$seed.csv; done
fi
