#!/bin/bash
# Session 37: candidate G of rule.md, both seeds at one thread each (resumable: rerun it), then
# the validation rows of both seeds, and the baseline check (session 25's seed 2 re-evaluated).
cd "$(dirname "$0")/../../../.."
G=docs/results/s37/seeds2048
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE THREADS=1 EVAL_ROOT=eval/s37
B=build/devel/lib/lidar_completion/lidar_completion
mkdir -p runs/s37 $G/rows
train() { $B train --config $G/seeds2048_seed$1.yaml --resume >> runs/s37/seeds2048_seed$1.log 2>&1; }
train 1 & train 2 & wait
for s in 1 2; do
  [ -f runs/s37/seeds2048_seed$s/model.pt ] || { echo "seed $s has no model yet"; exit 1; }
done
mkdir -p runs/s37/base25
[ -f runs/s37/base25/online_landau.pt ] || {
  git show 04d3802:models/online_landau.pt > runs/s37/base25/online_landau.pt &&
    git show 04d3802:models/online_landau.yaml > runs/s37/base25/online_landau.yaml
} || exit 1
val() { [ -f eval/s37/val14_visible_raw_$1/objects.csv ] || scripts/eval_sets "$2" $1 val > /dev/null; }
val g_seed1 runs/s37/seeds2048_seed1/model.pt & val g_seed2 runs/s37/seeds2048_seed2/model.pt & wait
val base25_seed2 runs/s37/base25/online_landau.pt
for n in g_seed1 g_seed2 base25_seed2; do
  cp eval/s37/val14_visible_raw_$n/objects.csv $G/rows/val14_visible_raw_$n.csv
done
python3 - $G/rows/val14_visible_raw_base25_seed2.csv docs/results/s25/rows/val14_visible_raw_mirror2.csv <<'PY' | tee $G/baseline_check.txt
import csv, sys
a = {r["name"]: float(r["cd_l1_x1e3"]) for r in csv.DictReader(open(sys.argv[1]))}
b = {r["name"]: float(r["cd_l1_x1e3"]) for r in csv.DictReader(open(sys.argv[2]))}
worst = max(abs(a[k] - b[k]) for k in b)
print(f"session 25's seed 2 re-evaluated: {len(a)} views, committed {len(b)}; largest CD-L1 x1e3 "
      f"difference {worst:.2e}: {'reproduces' if len(a) == len(b) and worst <= 1e-3 else 'DIFFERS'}")
PY
