#!/usr/bin/env bash
# Session 16: after chain2.sh, the protocol and validation evaluations of the wide run, then its seed 2.
cd /work/main
while pgrep -f runs/bf16/chain2.sh >/dev/null; do sleep 15; done
source scripts/common.sh
TOOL=build/devel/lib/lidar_completion/lidar_completion
name=seeds512w256_splice_landau_bf16_seed1
echo "== protocol and validation evaluations of $name $(date)"
lc_evaluate runs/$name/model.pt eval/$name
"$TOOL" eval --model runs/$name/model.pt --data data/cars --split val --out eval/val_$name --threads 2
echo "== seed 2 $(date)"
scripts/long_run runs/seeds512w256_splice_landau_bf16_seed2.yaml
"$TOOL" eval --model runs/seeds512w256_splice_landau_bf16_seed2/model.pt --data data/cars --split val \
  --out eval/val_seeds512w256_splice_landau_bf16_seed2 --threads 2
echo "== done $(date)"
