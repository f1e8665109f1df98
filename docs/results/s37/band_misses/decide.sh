#!/bin/bash
# Session 37: rule.md's tables, S against P (the shipped model's runs, whose rows are P's own).
# Usage: decide.sh val (criteria 1-3) | decide.sh test (criterion 4: S's test views first).
cd "$(dirname "$0")/../../../.."
D=docs/results/s37/band_misses
S=s37
source docs/results/s36/band_lib.sh
P=docs/results/s36/band_from_parent/rows
set=${1:-val}
prefix=val14_visible_raw
[ "$set" = test ] && prefix=alltest_visible
if [ "$set" = test ]; then
  test_rows s_seed1 & test_rows s_seed2 & wait
fi
seed_tables "rule.md on the $set views: S against P, both seeds pooled; then each seed" \
  $D/decision_$set.md $P/${prefix}_p_seed1.csv,$P/${prefix}_p_seed2.csv \
  $R/${prefix}_s_seed1.csv,$R/${prefix}_s_seed2.csv
