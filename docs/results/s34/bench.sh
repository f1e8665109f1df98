#!/bin/bash
# Session 34: the live path's rate with 256 and 2,048 remembered points (refit_rule.md, step 3).
cd "$(dirname "$0")/../../.."
for run in 1 2; do
  for n in 256 2048; do
    PROBE=0 SEGMENTATION=clusters NO_MMD=1 ACCUMULATION_MAX_POINTS=$n scripts/bench_replay 1 > docs/results/s34/bench/bench_${n}_$run.out 2>&1
    cp build/bench/replay_1x.json docs/results/s34/bench/bench_${n}_$run.json
  done
done
