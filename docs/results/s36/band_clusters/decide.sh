#!/bin/bash
# Session 36: rule.md's tables, CP against its controls. Usage: decide.sh val (criteria 1-3) |
# decide.sh test (criterion 4: the test drives first).
cd "$(dirname "$0")/../../../.."
D=docs/results/s36/band_clusters
source docs/results/s36/band_lib.sh
source $D/drives.sh
if [ "${1:-val}" = test ]; then
  drives cp_seed1 test 3 4 & drives cp_seed2 test 3 4 & wait
  drives k1 test 3 4 & drives k2 test 3 4 & wait
  {
    echo "# rule.md criterion 4: the test drives 3 and 4, the published completion, CP against its controls"
    gain 3 4
  } > $D/decision_test.md
  cat $D/decision_test.md
  exit 0
fi
{
  echo "# rule.md criterion 1: the validation drives 2 and 5, the published completion, CP against its controls"
  gain 2 5
  echo
  echo "# rule.md criteria 2-3: the validation views (exact boxes), both seeds pooled"
  python3 docs/results/s35/wheels/wheels_paired.py $R/val14_visible_raw_k1.csv,$R/val14_visible_raw_k2.csv \
    $R/val14_visible_raw_cp_seed1.csv,$R/val14_visible_raw_cp_seed2.csv
} > $D/decision_val.md
cat $D/decision_val.md
