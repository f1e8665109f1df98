#!/bin/bash
# Session 38: rule.md's latency of GK, read after a decision to ship. bench_model's per-object
# latency (the Completer with the node's projection, 2 threads, p50 / p99 over 1,000 objects) and
# the ten-car scan, the shipped cluster model and GK seed 1 alternating three times in one
# sitting. Run it with nothing else running.
cd "$(dirname "$0")/../../../.."
G=docs/results/s38/clusters_g
export OMP_WAIT_POLICY=PASSIVE
for i in 1 2 3; do
  for m in runs/s38/parent_k1/online_landau_clusters.pt runs/s38/gk_seed1/model.pt; do
    echo "== round $i: $m"
    LC_BENCH_MODEL=$m build/devel/lib/lidar_completion/bench_model \
      --benchmark_filter='ShippedCompleter/radius_x1e3:50|ShippedTenCarScan/threads:2' 2>&1 |
      grep '^BM_'
  done
done | tee $G/latency.txt
