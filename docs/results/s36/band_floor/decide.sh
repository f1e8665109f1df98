#!/bin/bash
# Session 36: rule.md's tables, R against P (the shipped model's runs). Usage: decide.sh val
# (criteria 1-3) | decide.sh test (criterion 4: R's test views first, then the table).
cd "$(dirname "$0")/../../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
D=docs/results/s36/band_floor
R=$D/rows
P=docs/results/s36/band_from_parent/rows
set=${1:-val}
prefix=val14_visible_raw
[ "$set" = test ] && prefix=alltest_visible
test_rows() {  # all 576 test views, visible surface, projected (as the node publishes)
  [ -f eval/s36/alltest_visible_$1/objects.csv ] ||
    $B eval --threads 1 --model runs/s36/band_$1/model.pt --data data/cars \
      --complete-surface visible --out eval/s36/alltest_visible_$1 > /dev/null 2>&1 || return 1
  cp eval/s36/alltest_visible_$1/objects.csv $R/alltest_visible_$1.csv
}
if [ "$set" = test ]; then
  test_rows r_seed1 & test_rows r_seed2 & wait
fi
for s in 1 2; do cp $P/${prefix}_p_seed$s.csv $R/${prefix}_p_seed$s.csv; done
# Two seeds as one paired sample: each seed's view names get the seed appended.
python3 - "$R" "$prefix" <<'PY'
import csv, sys
R, prefix = sys.argv[1], sys.argv[2]
for arm in ("p", "r"):
    rows = []
    for seed in ("1", "2"):
        for r in csv.DictReader(open(f"{R}/{prefix}_{arm}_seed{seed}.csv")):
            r["name"] = r["name"] + "#" + seed
            rows.append(r)
    with open(f"{R}/{prefix}_{arm}_2seeds.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
PY
{
  echo "# rule.md on the $set views: R against P, both seeds pooled; then each seed"
  python3 docs/results/s35/wheels/wheels_paired.py $R/${prefix}_p_2seeds.csv $R/${prefix}_r_2seeds.csv
  for s in 1 2; do
    python3 docs/results/s35/wheels/wheels_paired.py $R/${prefix}_p_seed$s.csv $R/${prefix}_r_seed$s.csv
  done
} > $D/decision_$set.md
cat $D/decision_$set.md
