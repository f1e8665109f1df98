#!/usr/bin/env bash
# Session 22: the 4x box-noise candidate (one seed, 2 threads), then the rule's four drives past
# the 14 validation meshes and the held-out drives 3 and 4 (docs/RESULTS.md, "Four times the
# noise"). Resumable: the trainer resumes from its checkpoint, finished records are kept.
cd "$(dirname "$0")/../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
TOOL=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s22
CONFIG=config/train/seeds512_splice_landau_boxnoise4x_visible_bf16.yaml
RUN=runs/seeds512_splice_landau_boxnoise4x_visible_bf16_seed1
mkdir -p runs/s22
"$TOOL" train --config $CONFIG --resume > runs/s22/boxnoise4x.log 2>&1 || exit 1
cp $CONFIG $RUN/config.yaml
run() {  # NAME SEED [options]
  local name=$1 seed=$2; shift 2
  [ -s "$R/records_$name.csv" ] && return 0
  "$TOOL" segment-eval --frames 40 --seed "$seed" --model $RUN/model.pt \
    --complete-surface visible --records "$R/records_$name.csv.part" --threads 1 "$@" \
    > "$R/segment_eval_$name.json" 2>/dev/null && mv "$R/records_$name.csv.part" "$R/records_$name.csv"
  echo "$name done $(date +%T)"
}
run b4_val14_s7 7 --source all --split val & run b4_val14_s8 8 --source all --split val; wait
run b4_val14_s9 9 --source all --split val & run b4_val14_s10 10 --source all --split val; wait
run b4_s3_visible 3 & run b4_s4_visible 4; wait
for key in b3 b4; do  # the four drives pooled (b3's records: eval_clusters_val14.sh)
  head -1 $R/records_${key}_val14_s7.csv > /tmp/val14_$key.csv
  for seed in 7 8 9 10; do tail -n +2 $R/records_${key}_val14_s$seed.csv >> /tmp/val14_$key.csv; done
done
python3 scripts/box_cost.py /tmp/val14_b3.csv /tmp/val14_b4.csv
for s in 3 4; do
  python3 scripts/box_cost.py docs/results/s21/records_b3_s${s}_visible.csv $R/records_b4_s${s}_visible.csv
done
