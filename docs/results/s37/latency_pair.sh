#!/bin/bash
# latency_pair.sh OLD NEW OUT: bench_model's per-object latency (the Completer with the node's
# projection, 2 threads, p50 / p99 over 1,000 objects) and the ten-car scan, model files OLD and
# NEW alternating three times in one sitting, into OUT. Run it with nothing else running. The
# latency.sh of sessions 37 and 38 call it.
cd "$(dirname "$0")/../../.."
export OMP_WAIT_POLICY=PASSIVE
for i in 1 2 3; do
  for m in "$1" "$2"; do
    echo "== round $i: $m"
    LC_BENCH_MODEL=$m build/devel/lib/lidar_completion/bench_model \
      --benchmark_filter='ShippedCompleter/radius_x1e3:50|ShippedTenCarScan/threads:2' 2>&1 |
      grep '^BM_'
  done
done | tee "$3"
