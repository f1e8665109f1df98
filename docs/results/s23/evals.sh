#!/bin/bash
# Session 23: the box-input runs (box1, box2) against session 20's two runs of the same recipe
# without the box (base1, base2; base2 is the shipped models/online_landau.pt). Folders under
# eval/s23/. Usage: evals.sh [names...] (default: all four), THREADS=N (default 2).
# val14_visible_raw_*: the rule (14 validation meshes, visible truth, the network's own points);
# val_visible_raw_*: the 4 validation meshes of data/cars, as the earlier rules;
# alltest_{mesh,visible}_*: all 576 test views against each truth, projected (the node's
# default); proto_*: the 200-view protocol (every triangle, projected), the goal table's;
# kitti_*: all 459 road-free KITTI-sim cars and the real PCN car, projected.
cd "$(dirname "$0")/../../.."
B=build/devel/lib/lidar_completion/lidar_completion
E() { "$B" eval --threads "${THREADS:-2}" "$@" > /dev/null || echo "FAILED: eval $*"; }
declare -A model=(
  [base1]=runs/seeds512_splice_landau_visible_bf16_seed1/model.pt
  [base2]=runs/seeds512_splice_landau_visible_bf16_seed2/model.pt
  [box1]=runs/seeds512_splice_landau_visible_boxinput_bf16_seed1/model.pt
  [box2]=runs/seeds512_splice_landau_visible_boxinput_bf16_seed2/model.pt)
names=("$@")
[ $# -eq 0 ] && names=(base1 base2 box1 box2)
for name in "${names[@]}"; do
  m=${model[$name]}
  E --model "$m" --data data/cars_val14 --split val --complete-surface visible \
    --surface-projection 0 --out eval/s23/val14_visible_raw_$name
  E --model "$m" --data data/cars --split val --complete-surface visible \
    --surface-projection 0 --out eval/s23/val_visible_raw_$name
  for t in mesh visible; do
    E --model "$m" --data data/cars --complete-surface $t --out eval/s23/alltest_${t}_$name
  done
  E --model "$m" --data data/cars --limit 200 --out eval/s23/proto_$name
  E --model "$m" --kitti data/kitti_sim/clear005/cars --real ../shared/data/real/pcn_demo_car.pcd \
    --bank data/cars/train/complete --out eval/s23/kitti_$name
done
