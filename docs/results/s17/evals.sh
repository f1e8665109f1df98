#!/usr/bin/env bash
# Session 17: the surface projection on the shipped model (raw references: eval/val_shipped,
# eval/ref_shipped, eval/proto_shipped), then the 40,000-step runs' evaluations (network's own points).
cd /work/main
source scripts/common.sh
TOOL=build/devel/lib/lidar_completion/lidar_completion
M=models/online_landau.pt
while pgrep -f "train --config runs/seeds512_splice_landau_40k" >/dev/null; do sleep 10; done
echo "== projection on the shipped model $(date)"
"$TOOL" eval --model $M --data data/cars --split val --out eval/val_shipped_proj --threads 2 --surface-projection 0.05 > /dev/null 2>&1
LC_SURFACE_PROJECTION=0.05 lc_evaluate_all $M eval/alltest_shipped_proj > /dev/null 2>&1
LC_SURFACE_PROJECTION=0.05 lc_evaluate $M eval/proto_shipped_proj > /dev/null 2>&1
for s in 1 2; do
  n=seeds512_splice_landau_40k_bf16_seed$s
  echo "== $n $(date)"
  "$TOOL" eval --model runs/$n/model.pt --data data/cars --split val --out eval/val_$n --threads 2 --surface-projection 0 > /dev/null 2>&1
  lc_evaluate_all runs/$n/model.pt eval/alltest_$n > /dev/null 2>&1
  lc_evaluate runs/$n/model.pt eval/$n > /dev/null 2>&1
done
echo "== done $(date)"
