#!/bin/bash
# Session 38: rule.md's latency, read after the decision. bench_model's per-object latency (the Completer with the
# node's projection, 2 threads, p50 / p99 over 1,000 objects) and the ten-car scan, the shipped
# network and GQ seed 1 (before it is shipped) alternating three times in one sitting. Run it with nothing else running.
cd "$(dirname "$0")/../../../.."
G=docs/results/s38/gp_band_weight
export OMP_WAIT_POLICY=PASSIVE
for i in 1 2 3; do
  for m in models/online_landau.pt runs/s38/band_gq_seed1/model.pt; do
    echo "== round $i: $m"
    LC_BENCH_MODEL=$m build/devel/lib/lidar_completion/bench_model \
      --benchmark_filter='ShippedCompleter/radius_x1e3:50|ShippedTenCarScan/threads:2' 2>&1 |
      grep '^BM_'
  done
done | tee $G/latency.txt
