#!/usr/bin/env bash
# Session 22: the shipped clusters model (2x box noise) against the 3x candidate on four drives
# past the 14 validation meshes (the 4 of sessions 1-21 and the ten sweethome3d-furniture cars),
# whole-vehicle boxes, 40 sweeps, against the visible surface (docs/RESULTS.md, "14 validation
# meshes"). Two runs side by side; resumable.
cd "$(dirname "$0")/../../.."
export OMP_WAIT_POLICY=PASSIVE
TOOL=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s22
declare -A MODEL=([b2]=models/online_landau_clusters.pt
  [b3]=runs/seeds512_splice_landau_boxnoise3x_visible_bf16_seed1/model.pt)
run() {  # MODEL_KEY SEED
  local key=$1 seed=$2 name="${1}_val14_s${2}"
  [ -s "$R/records_$name.csv" ] && return 0
  "$TOOL" segment-eval --frames 40 --seed "$seed" --model "${MODEL[$key]}" --source all \
    --split val --complete-surface visible --records "$R/records_$name.csv.part" --threads 1 \
    > "$R/segment_eval_$name.json" 2>/dev/null && mv "$R/records_$name.csv.part" "$R/records_$name.csv"
  echo "$name done $(date +%T)"
}
for seed in 7 8 9 10; do run b2 $seed & run b3 $seed; wait; done
for key in b2 b3; do
  head -1 $R/records_${key}_val14_s7.csv > /tmp/val14_$key.csv
  for seed in 7 8 9 10; do tail -n +2 $R/records_${key}_val14_s$seed.csv >> /tmp/val14_$key.csv; done
done
python3 scripts/box_cost.py /tmp/val14_b2.csv /tmp/val14_b3.csv
