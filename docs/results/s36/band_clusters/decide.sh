#!/bin/bash
# Session 36: rule.md's tables, CP against its controls. Usage: decide.sh val (criteria 1-3) |
# decide.sh test (criterion 4: the test drives first).
cd "$(dirname "$0")/../../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
D=docs/results/s36/band_clusters
R=$D/rows
if [ "${1:-val}" = test ]; then
  P="--clutter --source all --frames 50 --tracking-world-frame --fixed-frame --parked-only"
  P="$P --boxes clusters --max-accumulated 2048 --split test"
  run() {  # name model
    for d in 3 4; do
      [ -f $R/drive_${d}_$1.csv ] || $B track-eval --model $2 $P --seed $d \
        --records $R/drive_${d}_$1.csv > $R/drive_${d}_$1.json 2> /dev/null
    done
  }
  run cp_seed1 runs/s36/band_cp_seed1/model.pt & run cp_seed2 runs/s36/band_cp_seed2/model.pt & wait
  run k1 models/online_landau_clusters.pt & run k2 runs/s33/finetune_clusters_seed2/model.pt & wait
  {
    echo "# rule.md criterion 4: the test drives 3 and 4, the published completion, CP against its controls"
    python3 scripts/track_gain.py --base $R/drive_3_k1.csv,$R/drive_4_k1.csv \
      --base $R/drive_3_k2.csv,$R/drive_4_k2.csv --new $R/drive_3_cp_seed1.csv,$R/drive_4_cp_seed1.csv \
      --new $R/drive_3_cp_seed2.csv,$R/drive_4_cp_seed2.csv
  } > $D/decision_test.md
  cat $D/decision_test.md
  exit 0
fi
python3 - "$R" <<'PY'
import csv, sys
R = sys.argv[1]
for arm, names in (("control", ("k1", "k2")), ("cp", ("cp_seed1", "cp_seed2"))):
    rows = []
    for seed, name in zip(("1", "2"), names):
        for r in csv.DictReader(open(f"{R}/val14_visible_raw_{name}.csv")):
            r["name"] = r["name"] + "#" + seed
            rows.append(r)
    with open(f"{R}/val14_visible_raw_{arm}_2seeds.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
PY
{
  echo "# rule.md criterion 1: the validation drives 2 and 5, the published completion, CP against its controls"
  python3 scripts/track_gain.py --base $R/drive_2_k1.csv,$R/drive_5_k1.csv \
    --base $R/drive_2_k2.csv,$R/drive_5_k2.csv --new $R/drive_2_cp_seed1.csv,$R/drive_5_cp_seed1.csv \
    --new $R/drive_2_cp_seed2.csv,$R/drive_5_cp_seed2.csv
  echo
  echo "# rule.md criteria 2-3: the validation views (exact boxes), both seeds pooled"
  python3 docs/results/s35/wheels/wheels_paired.py $R/val14_visible_raw_control_2seeds.csv \
    $R/val14_visible_raw_cp_2seeds.csv
} > $D/decision_val.md
cat $D/decision_val.md
