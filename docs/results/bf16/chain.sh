#!/usr/bin/env bash
# Session 16: bfloat16 training products, paired against the float32 runs of the same configs.
set -e
cd /work/main
source scripts/common.sh
lc_training_env
TOOL=build/devel/lib/lidar_completion/lidar_completion
one() {  # base-config name-of-run
  local base="$1" name="$2"
  sed -e "s|^out_dir: .*|out_dir: runs/bf16/$name|" -e "s|^num_threads: .*|num_threads: 2|" "$base" > "runs/bf16/$name.yaml"
  echo "training_matmul_dtype: bfloat16" >> "runs/bf16/$name.yaml"
  [ -f "eval/bf16/$name/results.json" ] && return 0
  echo "== train $name $(date)"
  "$TOOL" train --config "runs/bf16/$name.yaml" --resume
  cp "runs/bf16/$name.yaml" "runs/bf16/$name/config.yaml"
  echo "== eval $name $(date)"
  "$TOOL" eval --model "runs/bf16/$name/model.pt" --data data/cars --kitti data/kitti_sim/clear005/cars \
    --out "eval/bf16/$name" --threads 2
  echo "== done $name $(date)"
}
mkdir -p eval/bf16
one runs/scaling_m33_seed1.yaml m33_seed1
one runs/scaling_m33_seed2.yaml m33_seed2
one config/train/seeds512_landau.yaml seeds512_landau_seed1
