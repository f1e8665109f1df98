#!/bin/bash
# Session 36: rule.md's tables. Usage: decide.sh val (criteria 1-3) | decide.sh test (criterion 4:
# evaluates P's test views first, then the guard's table). The controls: session 33's rows when
# reproduction.txt says the rerun is bit-identical, else the reruns' own rows.
cd "$(dirname "$0")/../../../.."
D=docs/results/s36/band_from_parent
source docs/results/s36/band_lib.sh
set=${1:-val}
prefix=val14_visible_raw
[ "$set" = test ] && prefix=alltest_visible
control=docs/results/s33/rows/${prefix}_t1.csv,docs/results/s33/rows/${prefix}_t2.csv
arms="p_seed1 p_seed2"
if ! grep -q bit-identical $D/reproduction.txt; then
  control=$R/${prefix}_c_seed1.csv,$R/${prefix}_c_seed2.csv
  arms="$arms c_seed1 c_seed2"
fi
if [ "$set" = test ]; then
  for a in $arms; do test_rows $a & done
  wait
fi
seed_tables "rule.md on the $set views: P against its control, both seeds pooled; then each seed" \
  $D/decision_$set.md $control $R/${prefix}_p_seed1.csv,$R/${prefix}_p_seed2.csv
