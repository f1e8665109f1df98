#!/bin/bash
# Session 25: the canonical-side runs (canon1, canon2) against the mirror encoder (mirror1,
# mirror2; seed 2 is the shipped model) and session 20's runs (base1, base2), rows committed in
# docs/results/s25/rows/ and docs/results/s23/rows/. Folders under eval/s25/. Then the rule's
# comparisons (canonical_side_rule.md):
#   python3 scripts/summarize_experiment.py --compare \
#     eval/s25/val14_visible_raw_mirror1,eval/s25/val14_visible_raw_mirror2 \
#     eval/s25/val14_visible_raw_canon1,eval/s25/val14_visible_raw_canon2
#   (and base1,base2 against canon1,canon2, reported). Usage: evals_canonside.sh [names...]
#   (default: canon1 canon2), THREADS=N (default 2).
cd "$(dirname "$0")/../../.."
B=build/devel/lib/lidar_completion/lidar_completion
E() { "$B" eval --threads "${THREADS:-2}" "$@" > /dev/null || echo "FAILED: eval $*"; }
R=docs/results/s25/rows
for n in mirror1 mirror2 base2; do
  mkdir -p eval/s25/val14_visible_raw_$n && cp $R/val14_visible_raw_$n.csv eval/s25/val14_visible_raw_$n/objects.csv
done
mkdir -p eval/s25/val14_visible_raw_base1
cp docs/results/s23/rows/val14_visible_raw_base1.csv eval/s25/val14_visible_raw_base1/objects.csv
names=("$@")
[ $# -eq 0 ] && names=(canon1 canon2)
for name in "${names[@]}"; do
  m=runs/seeds512_splice_landau_visible_canonside_seed${name#canon}/model.pt
  E --model "$m" --data data/cars_val14 --split val --complete-surface visible \
    --surface-projection 0 --out eval/s25/val14_visible_raw_$name
  # Read after the decision.
  for t in mesh visible; do
    E --model "$m" --data data/cars --complete-surface $t --out eval/s25/alltest_${t}_$name
  done
  E --model "$m" --data data/cars --limit 200 --out eval/s25/proto_$name
  E --model "$m" --kitti data/kitti_sim/clear005/cars --real ../shared/data/real/pcn_demo_car.pcd \
    --bank data/cars/train/complete --out eval/s25/kitti_$name
done
