#!/bin/bash
# Session 38: candidate GQ of rule.md, both seeds at one thread each, then the validation rows;
# resumable: rerun it (needs GP's stage-1 runs, docs/results/s37/seeds2048_continued/run.sh).
# The rule's tables: decide.sh val|test.
cd "$(dirname "$0")/../../../.."
D=docs/results/s38/gp_band_weight
S=s38
source docs/results/s36/band_lib.sh
for s in 1 2; do
  [ -f runs/s37/seeds2048_swa_ufo_seed$s/model.pt ] ||
    { echo "no GP stage-1 model for seed $s: run docs/results/s37/seeds2048_continued/run.sh"; exit 1; }
done
train gq_seed1 & train gq_seed2 & wait
val_rows gq_seed1 & val_rows gq_seed2 & wait
