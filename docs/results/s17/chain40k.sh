#!/usr/bin/env bash
# Session 17: the shipped recipe at 40,000 steps (bfloat16 products), seeds 1 and 2 side by side at
# 1 thread each, then each one's validation-split evaluation.
cd /work/main
TOOL=build/devel/lib/lidar_completion/lidar_completion
run() {  # CONFIG NAME
  scripts/long_run "$1" > runs/s17/$2.log 2>&1
  "$TOOL" eval --model runs/$2/model.pt --data data/cars --split val --out eval/val_$2 --threads 1 \
    > runs/s17/val_$2.log 2>&1
  echo "== $2 done $(date)"
}
echo "== start $(date)"
run config/train/seeds512_splice_landau_40k_bf16.yaml seeds512_splice_landau_40k_bf16_seed1 &
run runs/seeds512_splice_landau_40k_bf16_seed2.yaml seeds512_splice_landau_40k_bf16_seed2 &
wait
echo "== all done $(date)"
