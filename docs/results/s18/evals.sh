#!/usr/bin/env bash
# Session 18: the evaluations behind the projection's new settings (docs/RESULTS.md, "Session 18:
# on in the node"; docs/BENCHMARKS.md). Run by hand in this order; each step's build is the commit
# that introduced the setting it varies.
cd /work/main
source scripts/common.sh
TOOL=build/devel/lib/lidar_completion/lidar_completion
M=models/online_landau.pt
# 1. The bounded search (7793e9d): identical rows to session 17's eval/val_shipped_proj_mirror.
"$TOOL" eval --model $M --data data/cars --split val --out /tmp/val_new
# 2. The thinning (2da6a6f), 32 neighbours: the validation sweep, then the test views.
for m in 0 1024 2048 4096 8192; do
  "$TOOL" eval --model $M --data data/cars --split val --surface-max-points $m --out /tmp/val_m$m
done
scripts/paired_stats.py /tmp/val_m0 /tmp/val_m4096
scripts/paired_stats.py /tmp/val_m0 /tmp/val_m2048
LC_SURFACE_PROJECTION=0.05 lc_evaluate_all $M eval/alltest_shipped_proj_thin
LC_SURFACE_PROJECTION=0.05 lc_evaluate $M eval/proto_shipped_proj_thin
# 3. 16 neighbours (the build after 2da6a6f with max_neighbors 16; 24 and 16 were first tried with
#    a temporary override of max_neighbors): the defaults now.
"$TOOL" eval --model $M --data data/cars --split val --out eval/val_shipped_proj_k16
LC_SURFACE_PROJECTION=0.05 lc_evaluate_all $M eval/alltest_shipped_proj_k16
LC_SURFACE_PROJECTION=0.05 lc_evaluate $M eval/proto_shipped_proj_k16
scripts/paired_stats.py eval/alltest_shipped_proj_thin eval/alltest_shipped_proj_k16
