#!/bin/bash
# Session 38: rule.md's latency, read after the decision: the model shipped before (P seed 1, the
# run named here) and GQ seed 1 (before it was shipped; ../../s37/latency_pair.sh).
cd "$(dirname "$0")/../../../.."
docs/results/s37/latency_pair.sh runs/s36/band_p_seed1/model.pt runs/s38/band_gq_seed1/model.pt \
  docs/results/s38/gp_band_weight/latency.txt
