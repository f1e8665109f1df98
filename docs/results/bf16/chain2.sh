#!/usr/bin/env bash
# Session 16: after chain.sh, the wide folding in bfloat16 on the spliced set (20,000 steps).
cd /work/main
while pgrep -f runs/bf16/chain.sh >/dev/null; do sleep 20; done
source scripts/common.sh
lc_training_env
TOOL=build/devel/lib/lidar_completion/lidar_completion
name=seeds512w256_splice_landau_bf16_seed1
echo "== train $name $(date)"
"$TOOL" train --config config/train/seeds512w256_splice_landau_bf16.yaml --resume || exit 1
cp config/train/seeds512w256_splice_landau_bf16.yaml runs/$name/config.yaml
echo "== eval $name $(date)"
"$TOOL" eval --model runs/$name/model.pt --data data/cars --kitti data/kitti_sim/clear005/cars \
  --out eval/alltest_$name --threads 2
echo "== done $name $(date)"
