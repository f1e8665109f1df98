#!/usr/bin/env bash
# Session 23, round 3: the default (0.5, 0.1) with the refinement at the paper's d0 (0.01 m)
# around the coarse heading, on the four drives past the 14 validation meshes (seeds 7-10),
# against round 2's records of (0.5, 0.1) and of the first fit; HELD_OUT=1 CAND=0.5_0.1: the two
# held-out drives past the test meshes (seeds 3, 4) against the first fit.
# Two runs side by side; resumable. Rule: docs/results/s23/heading_band_rule.md.
cd "$(dirname "$0")/../../.."
export OMP_WAIT_POLICY=PASSIVE
TOOL=build/devel/lib/lidar_completion/lidar_completion
R=runs/s23/heading3
mkdir -p $R
run() {  # BAND_D0 SEED SPLIT_ARGS...
  local cand=$1 seed=$2 name="c${1}_s${2}"
  shift 2
  [ -s "$R/records_$name.csv" ] && return 0
  "$TOOL" segment-eval --frames 40 --seed "$seed" --model models/online_landau_clusters.pt \
    --heading-band "${cand%_*}" --heading-min-distance "${cand#*_}" --complete-surface visible \
    --records "$R/records_$name.csv.part" --threads 1 "$@" > "$R/segment_eval_$name.json" \
    2>/dev/null && mv "$R/records_$name.csv.part" "$R/records_$name.csv"
  echo "$name done $(date +%T)"
}
pool() {  # CAND SEEDS... -> $R/pooled_c<cand>_<seeds>.csv
  local cand=$1 out="$R/pooled_c$1_$(echo "${@:2}" | tr ' ' '_').csv"
  shift
  head -1 "$R/records_c${cand}_s$1.csv" > "$out"
  for seed in "$@"; do tail -n +2 "$R/records_c${cand}_s$seed.csv" >> "$out"; done
}
if [ -z "$HELD_OUT" ]; then
  for cand in 0.5_0.1; do
    run $cand 7 --source all --split val & run $cand 8 --source all --split val; wait
    run $cand 9 --source all --split val & run $cand 10 --source all --split val; wait
    pool $cand 7 8 9 10
    python3 scripts/box_cost.py runs/s23/heading/pooled_h1_7_8_9_10.csv $R/pooled_c${cand}_7_8_9_10.csv
    python3 scripts/box_cost.py runs/s23/heading/pooled_c${cand}_7_8_9_10.csv $R/pooled_c${cand}_7_8_9_10.csv
  done
else
  for cand in ${CAND:?CAND=<band>_<d0>}; do run $cand 3 & run $cand 4; wait; done
  for seed in 3 4; do  # against the first fit's records (round 2; the fit then had no refinement change)
    python3 scripts/box_cost.py runs/s23/heading/records_c1_0.01_s$seed.csv $R/records_c${CAND}_s$seed.csv
  done
fi
