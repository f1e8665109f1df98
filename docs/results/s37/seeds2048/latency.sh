#!/bin/bash
# Session 37: rule.md's criterion 3, the shipped network (then session 36's P seed 1, the run
# named here) and G seed 1 (../latency_pair.sh).
cd "$(dirname "$0")/../../../.."
docs/results/s37/latency_pair.sh runs/s36/band_p_seed1/model.pt runs/s37/seeds2048_seed1/model.pt \
  docs/results/s37/seeds2048/latency.txt
