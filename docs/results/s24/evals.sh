#!/bin/bash
# Session 24: the mirror-encoder runs (mirror1, mirror2) against session 20's two runs of the same
# recipe without it (base1: its committed rows, docs/results/s23/rows/; base2: the shipped
# models/online_landau.pt, re-evaluated: its rows reproduce the committed ones to 1e-4 per view
# on session 24's AVX2 CPU). Folders under eval/s24/. Usage: evals.sh [names...] (default: all
# three), THREADS=N (default 2). Then the rule's comparison (docs/results/s24/mirror_encoder_rule.md):
#   python3 scripts/summarize_experiment.py --compare \
#     eval/s24/val14_visible_raw_base1,eval/s24/val14_visible_raw_base2 \
#     eval/s24/val14_visible_raw_mirror1,eval/s24/val14_visible_raw_mirror2
cd "$(dirname "$0")/../../.."
B=build/devel/lib/lidar_completion/lidar_completion
E() { "$B" eval --threads "${THREADS:-2}" "$@" > /dev/null || echo "FAILED: eval $*"; }
declare -A model=(
  [base2]=models/online_landau.pt
  [mirror1]=runs/seeds512_splice_landau_visible_mirrorenc_seed1/model.pt
  [mirror2]=runs/seeds512_splice_landau_visible_mirrorenc_seed2/model.pt)
mkdir -p eval/s24/val14_visible_raw_base1
cp docs/results/s23/rows/val14_visible_raw_base1.csv eval/s24/val14_visible_raw_base1/objects.csv
names=("$@")
[ $# -eq 0 ] && names=(base2 mirror1 mirror2)
for name in "${names[@]}"; do
  m=${model[$name]}
  # The rule: 14 validation meshes, visible truth, the network's own points.
  E --model "$m" --data data/cars_val14 --split val --complete-surface visible \
    --surface-projection 0 --out eval/s24/val14_visible_raw_$name
  # Read after the decision: all 576 test views (both truths, projected), the protocol,
  # KITTI-sim and the real car.
  for t in mesh visible; do
    E --model "$m" --data data/cars --complete-surface $t --out eval/s24/alltest_${t}_$name
  done
  E --model "$m" --data data/cars --limit 200 --out eval/s24/proto_$name
  E --model "$m" --kitti data/kitti_sim/clear005/cars --real ../shared/data/real/pcn_demo_car.pcd \
    --bank data/cars/train/complete --out eval/s24/kitti_$name
done
