#!/bin/bash
# Session 35: the seed-4 runs of rule_w3_confirm.md side by side at one thread each, then the
# test rows of all four models and the table; resumable: rerun it.
cd "$(dirname "$0")/../../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s35/wheels
mkdir -p runs/s35 eval/s35
for arm in c w3; do
  $B train --config $R/finetune_${arm}_seed4.yaml --resume >> runs/s35/wheels_${arm}_seed4.log 2>&1 &
done
wait
evaluate() {  # run name: all 576 test views, visible surface, projected
  [ -f eval/s35/alltest_visible_$2/objects.csv ] ||
    $B eval --threads 1 --model runs/s35/$1/model.pt --data data/cars --complete-surface visible \
      --out eval/s35/alltest_visible_$2 > /dev/null
}
evaluate wheels_c c3 & evaluate wheels_w3 w33 & wait
evaluate wheels_c_seed4 c4 & evaluate wheels_w3_seed4 w34 & wait
for n in c3 w33 c4 w34; do cp eval/s35/alltest_visible_$n/objects.csv $R/rows/alltest_visible_$n.csv; done
cp eval/s33/alltest_visible_t1/objects.csv $R/rows/alltest_visible_shipped.csv
# Two seeds as one paired sample: each seed's view names get the seed appended.
python3 - <<'PY'
import csv
R = "docs/results/s35/wheels/rows/"
def merge(out, parts):
    rows = []
    for path, seed in parts:
        for r in csv.DictReader(open(R + path)):
            r["name"] = r["name"] + "#" + seed
            rows.append(r)
    with open(R + out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
merge("alltest_visible_c_2seeds.csv", [("alltest_visible_c3.csv", "3"), ("alltest_visible_c4.csv", "4")])
merge("alltest_visible_w3_2seeds.csv", [("alltest_visible_w33.csv", "3"), ("alltest_visible_w34.csv", "4")])
merge("alltest_visible_shipped_2x.csv", [("alltest_visible_shipped.csv", "3"), ("alltest_visible_shipped.csv", "4")])
PY
{
  echo "# rule_w3_confirm.md: W3 against C on the test views, two seeds; W3 against the shipped model"
  python3 $R/wheels_paired.py $R/rows/alltest_visible_c_2seeds.csv $R/rows/alltest_visible_w3_2seeds.csv
  python3 $R/wheels_paired.py $R/rows/alltest_visible_shipped_2x.csv $R/rows/alltest_visible_w3_2seeds.csv
} > $R/decision_w3_confirm.md
