#!/usr/bin/env bash
# Session 26: the shipped clusters model (models/online_landau_clusters.pt) on the drives of
# docs/results/s25/clusters_mirrorenc_rule.md with today's segmenter. The rule's committed
# baseline records (docs/results/s22/records_b4_*) were made before session 23 changed the
# segmenter's heading fit, so their boxes are not the boxes the mirror-encoder run was scored
# with; these records are the same model on the same boxes. Then the rule's comparisons.
cd "$(dirname "$0")/../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
TOOL=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s26
run() {  # NAME SEED [options]
  local name=$1 seed=$2; shift 2
  [ -s "$R/records_$name.csv" ] && return 0
  "$TOOL" segment-eval --frames 40 --seed "$seed" --model models/online_landau_clusters.pt \
    --complete-surface visible --records "$R/records_$name.csv.part" --threads 1 "$@" \
    > "$R/segment_eval_$name.json" 2>/dev/null && mv "$R/records_$name.csv.part" "$R/records_$name.csv"
  echo "$name done $(date +%T)"
}
run b4now_val14_s7 7 --source all --split val & run b4now_val14_s8 8 --source all --split val; wait
run b4now_val14_s9 9 --source all --split val & run b4now_val14_s10 10 --source all --split val; wait
run b4now_s3_visible 3 & run b4now_s4_visible 4; wait
for key in b4now m4; do  # the four drives pooled
  d=$R; [ $key = m4 ] && d=docs/results/s25
  head -1 $d/records_${key}_val14_s7.csv > /tmp/val14_$key.csv
  for seed in 7 8 9 10; do tail -n +2 $d/records_${key}_val14_s$seed.csv >> /tmp/val14_$key.csv; done
done
python3 scripts/box_cost.py /tmp/val14_b4now.csv /tmp/val14_m4.csv
for s in 3 4; do
  python3 scripts/box_cost.py $R/records_b4now_s${s}_visible.csv docs/results/s25/records_m4_s${s}_visible.csv
done
