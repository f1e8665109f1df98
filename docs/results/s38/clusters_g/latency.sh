#!/bin/bash
# Session 38: rule.md's latency of GK, read after a decision to ship: the shipped cluster model
# and GK seed 1 (../../s37/latency_pair.sh).
cd "$(dirname "$0")/../../../.."
docs/results/s37/latency_pair.sh runs/s38/parent_k1/online_landau_clusters.pt \
  runs/s38/gk_seed1/model.pt docs/results/s38/clusters_g/latency.txt
