#!/usr/bin/env bash
# Session 21: the clusters model (A, models/online_landau_clusters.pt) against its two retrains
# against the visible surface (B2: box noise 2x, B3: 3x) on the cluster path (whole-vehicle
# boxes, 40 sweeps): the validation drive against the visible surface decides (docs/RESULTS.md),
# the held-out drives 3 and 4 are reported against both truths. Two runs side by side.
cd "$(dirname "$0")/../../.."
export OMP_WAIT_POLICY=PASSIVE
TOOL=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s21
declare -A MODEL=([clusters]=models/online_landau_clusters.pt
  [b2]=runs/seeds512_splice_landau_boxnoise2x_visible_bf16_seed1/model.pt
  [b3]=runs/seeds512_splice_landau_boxnoise3x_visible_bf16_seed1/model.pt)
run() {  # MODEL_KEY SEED SURFACE [options]
  local key=$1 seed=$2 surface=$3; shift 3
  local name="${key}_s${seed}_${surface}"
  [ -s "$R/records_$name.csv" ] && return 0  # resumable
  "$TOOL" segment-eval --frames 40 --seed "$seed" --model "${MODEL[$key]}" \
    --complete-surface "$surface" --records "$R/records_$name.csv.part" --threads 1 "$@" \
    > "$R/segment_eval_$name.json" 2>/dev/null && mv "$R/records_$name.csv.part" "$R/records_$name.csv"
  echo "$name done $(date +%T)"
}
run clusters 2 visible --split val & run b2 2 visible --split val; wait
run b3 2 visible --split val & run b2 3 visible; wait
run b3 3 visible & run b2 4 visible; wait
run b3 4 visible & run b2 3 mesh; wait
run b3 3 mesh & run b2 4 mesh; wait
run b3 4 mesh
for key in b2 b3; do
  python3 scripts/box_cost.py $R/records_clusters_s2_visible.csv $R/records_${key}_s2_visible.csv
done
# The follow-up rule (docs/RESULTS.md): two more validation drives decide between 2x and 3x.
run b2 5 visible --split val & run b3 5 visible --split val; wait
run b2 6 visible --split val & run b3 6 visible --split val; wait
for key in b2 b3; do
  cat $R/records_${key}_s5_visible.csv > /tmp/val56_$key.csv
  tail -n +2 $R/records_${key}_s6_visible.csv >> /tmp/val56_$key.csv
done
python3 scripts/box_cost.py /tmp/val56_b2.csv /tmp/val56_b3.csv
