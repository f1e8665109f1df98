#!/bin/bash
# Session 22: the 43-mesh runs against session 20's two runs of the same recipe on 33 meshes
# (base1, base2) and the shipped model. Every folder is under eval/s22/.
# val_visible_raw_*: the rule (validation split, visible truth, the network's own points).
# alltest_{mesh,visible}_*: all 576 test views against each truth, projected (the node's
# default); proto_*: the 200-view protocol (every triangle, projected), the goal table's;
# kitti_*: all 459 road-free KITTI-sim cars and the real PCN car, projected.
cd "$(dirname "$0")/../../.."
B=build/devel/lib/lidar_completion/lidar_completion
E() { "$B" eval --threads 2 "$@" > /dev/null || echo "FAILED: eval $*"; }
for m in base1:runs/seeds512_splice_landau_visible_bf16_seed1/model.pt \
         base2:runs/seeds512_splice_landau_visible_bf16_seed2/model.pt \
         sh3d1:runs/seeds512_splice_sh3d_landau_visible_bf16_seed1/model.pt \
         sh3d2:runs/seeds512_splice_sh3d_landau_visible_bf16_seed2/model.pt; do
  name=${m%%:*}; model=${m#*:}
  E --model "$model" --data data/cars --split val --complete-surface visible \
    --surface-projection 0 --out eval/s22/val_visible_raw_$name
  for t in mesh visible; do
    E --model "$model" --data data/cars --complete-surface $t --out eval/s22/alltest_${t}_$name
  done
  E --model "$model" --data data/cars --limit 200 --out eval/s22/proto_$name
  E --model "$model" --kitti data/kitti_sim/clear005/cars --real ../shared/data/real/pcn_demo_car.pcd \
    --bank data/cars/train/complete --out eval/s22/kitti_$name
done
