#!/usr/bin/env bash
# Session 25: the cluster path's model with the mirror encoder (rule: clusters_mirrorenc_rule.md),
# then the rule's four drives past the 14 validation meshes and the held-out drives 3 and 4.
# Resumable: the trainer resumes from its checkpoint, finished records are kept. On a fresh
# machine first: cp -r docs/results/s25/runs/* runs/ (data: the config header's dataset line).
cd "$(dirname "$0")/../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
TOOL=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s25
CONFIG=config/train/seeds512_splice_landau_boxnoise4x_visible_mirrorenc.yaml
RUN=runs/seeds512_splice_landau_boxnoise4x_visible_mirrorenc_seed1
mkdir -p runs/s25
"$TOOL" train --config $CONFIG --resume >> runs/s25/clusters_mirrorenc.log 2>&1 || exit 1
cp $CONFIG $RUN/config.yaml
run() {  # NAME SEED [options]
  local name=$1 seed=$2; shift 2
  [ -s "$R/records_$name.csv" ] && return 0
  "$TOOL" segment-eval --frames 40 --seed "$seed" --model $RUN/model.pt \
    --complete-surface visible --records "$R/records_$name.csv.part" --threads 1 "$@" \
    > "$R/segment_eval_$name.json" 2>/dev/null && mv "$R/records_$name.csv.part" "$R/records_$name.csv"
  echo "$name done $(date +%T)"
}
run m4_val14_s7 7 --source all --split val & run m4_val14_s8 8 --source all --split val; wait
run m4_val14_s9 9 --source all --split val & run m4_val14_s10 10 --source all --split val; wait
run m4_s3_visible 3 & run m4_s4_visible 4; wait
for key in b4 m4; do  # the four drives pooled
  d=docs/results/s22; [ $key = m4 ] && d=$R
  head -1 $d/records_${key}_val14_s7.csv > /tmp/val14_$key.csv
  for seed in 7 8 9 10; do tail -n +2 $d/records_${key}_val14_s$seed.csv >> /tmp/val14_$key.csv; done
done
python3 scripts/box_cost.py /tmp/val14_b4.csv /tmp/val14_m4.csv
for s in 3 4; do
  python3 scripts/box_cost.py docs/results/s22/records_b4_s${s}_visible.csv $R/records_m4_s${s}_visible.csv
done
