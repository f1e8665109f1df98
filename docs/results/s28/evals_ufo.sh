#!/bin/bash
# Session 28: the continuation on the set with UFO:AI's five cars (ufo1, ufo2) against session
# 27's on the old set (swa1, swa2: rows committed in docs/results/s27/rows/). Folders under
# eval/s28/. Then the rule's comparison (ufoai_rule.md):
#   python3 scripts/summarize_experiment.py --compare \
#     eval/s28/val14_visible_raw_swa1,eval/s28/val14_visible_raw_swa2 \
#     eval/s28/val14_visible_raw_ufo1,eval/s28/val14_visible_raw_ufo2
# Usage: evals_ufo.sh [val|after] (default val: the rule's rows only; after: the test views,
# the protocol, KITTI-sim and the real car, read after the decision), THREADS=N (default 2).
cd "$(dirname "$0")/../../.."
B=build/devel/lib/lidar_completion/lidar_completion
E() { "$B" eval --threads "${THREADS:-2}" "$@" > /dev/null || echo "FAILED: eval $*"; }
R=docs/results/s27/rows
for n in swa1 swa2; do
  mkdir -p eval/s28/val14_visible_raw_$n && cp $R/val14_visible_raw_$n.csv eval/s28/val14_visible_raw_$n/objects.csv
done
for s in 1 2; do
  m=runs/seeds512_splice_landau_visible_mirrorenc_swa_ufo_seed$s/model.pt
  if [ "${1:-val}" = val ]; then
    E --model "$m" --data data/cars_val14 --split val --complete-surface visible \
      --surface-projection 0 --out eval/s28/val14_visible_raw_ufo$s
    continue
  fi
  for t in mesh visible; do
    E --model "$m" --data data/cars --complete-surface $t --out eval/s28/alltest_${t}_ufo$s
  done
  E --model "$m" --data data/cars --limit 200 --out eval/s28/proto_ufo$s
  E --model "$m" --kitti data/kitti_sim/clear005/cars --real ../shared/data/real/pcn_demo_car.pcd \
    --bank data/cars/train/complete --out eval/s28/kitti_ufo$s
done
