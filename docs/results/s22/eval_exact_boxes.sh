#!/usr/bin/env bash
# Session 22: the 3x (B3) and 4x (B4) clusters models with exact boxes (usage: eval_exact_boxes.sh
# [b3|b4], default b3): PCN's protocol (network's points, every
# triangle; its model card, models/online_landau_clusters.eval.md), and all 576 test views as the
# node publishes them (projected) against both truths, beside the 2x model it replaces (session
# 21's rows: eval/s21_clusters_b2_alltest_*, docs/results/s21/s21_clusters_b2_alltest_*).
cd "$(dirname "$0")/../../.."
export OMP_WAIT_POLICY=PASSIVE
TOOL=build/devel/lib/lidar_completion/lidar_completion
KEY=${1:-b3}
NEW=runs/seeds512_splice_landau_boxnoise${KEY#b}x_visible_bf16_seed1/model.pt
"$TOOL" eval --model "$NEW" --data data/cars --limit 200 --kitti data/kitti_sim/cars \
  --real ../shared/data/real/pcn_demo_car.pcd --out eval/s22_clusters_${KEY}_protocol --threads 1 \
  --surface-projection 0 > /dev/null 2>&1 &
for s in mesh visible; do
  "$TOOL" eval --model "$NEW" --data data/cars --complete-surface $s \
    --out eval/s22_clusters_${KEY}_alltest_$s --threads 1 > /dev/null 2>&1
done
wait
