#!/bin/bash
# Session 20: the visible-surface runs against the shipped model. Every folder is under eval/.
# val_visible_raw_*: the rule (validation split, visible truth, the network's own points).
# alltest_{mesh,visible}[_raw]_*: all 576 test views against each truth, projected (the node's
# default) and raw; proto_*: the 200-view protocol (every triangle, projected), the goal table's;
# kitti_*: all 459 road-free KITTI-sim cars and the real PCN car, projected.
cd /work/main
B=build/devel/lib/lidar_completion/lidar_completion
E() { "$B" eval --threads 2 "$@" > /dev/null || echo "FAILED: eval $*"; }
for m in shipped:models/online_landau.pt \
         visible1:runs/seeds512_splice_landau_visible_bf16_seed1/model.pt \
         visible2:runs/seeds512_splice_landau_visible_bf16_seed2/model.pt; do
  name=${m%%:*}; model=${m#*:}
  E --model "$model" --data data/cars --split val --complete-surface visible \
    --surface-projection 0 --out eval/s20/val_visible_raw_$name
  for t in mesh visible; do
    E --model "$model" --data data/cars --complete-surface $t --out eval/s20/alltest_${t}_$name
    E --model "$model" --data data/cars --complete-surface $t --surface-projection 0 \
      --out eval/s20/alltest_${t}_raw_$name
  done
  E --model "$model" --data data/cars --limit 200 --out eval/s20/proto_$name
  E --model "$model" --kitti data/kitti_sim/clear005/cars --real ../shared/data/real/pcn_demo_car.pcd \
    --bank data/cars/train/complete --out eval/s20/kitti_$name
done
