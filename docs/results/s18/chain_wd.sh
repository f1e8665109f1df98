#!/usr/bin/env bash
# Session 18: the shipped recipe with weight_decay 0.1 (bfloat16 products), seeds 1 and 2 side by
# side at 1 thread each, then each one's validation-split evaluation.
cd /work/main
TOOL=build/devel/lib/lidar_completion/lidar_completion
run() {  # CONFIG NAME
  scripts/long_run "$1" > runs/s18/$2.log 2>&1
  "$TOOL" eval --model runs/$2/model.pt --data data/cars --split val --surface-projection 0 \
    --out eval/val_$2 --threads 1 > runs/s18/val_$2.log 2>&1
  echo "== $2 done $(date)"
}
echo "== start $(date)"
run config/train/seeds512_splice_landau_wd_bf16.yaml seeds512_splice_landau_wd_bf16_seed1 &
run runs/seeds512_splice_landau_wd_bf16_seed2.yaml seeds512_splice_landau_wd_bf16_seed2 &
wait
echo "== all done $(date)"
