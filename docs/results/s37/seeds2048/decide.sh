#!/bin/bash
# Session 37: rule.md's table (criteria 1-2): G against session 25's mirror-encoder runs, both
# seeds pooled, then each seed. Seed 1's baseline rows are session 25's (they predate the band's
# columns, so its dense views' band figures are missing: wheels_paired.py takes the dense views
# from G's rows); seed 2's are its model re-evaluated here, once baseline_check.txt says they
# reproduce session 25's. Criterion 3 (latency) is bench_model's, in docs/BENCHMARKS.md.
cd "$(dirname "$0")/../../../.."
G=docs/results/s37/seeds2048
A1=docs/results/s25/rows/val14_visible_raw_mirror1.csv
A2=$G/rows/val14_visible_raw_base25_seed2.csv
grep -q reproduces $G/baseline_check.txt || { echo "the baseline check has not passed"; exit 1; }
{
  echo "# rule.md on the validation views: G against session 25's runs, both seeds pooled; then each seed"
  python3 docs/results/s35/wheels/wheels_paired.py $A1,$A2 \
    $G/rows/val14_visible_raw_g_seed1.csv,$G/rows/val14_visible_raw_g_seed2.csv
  python3 docs/results/s35/wheels/wheels_paired.py $A1 $G/rows/val14_visible_raw_g_seed1.csv
  python3 docs/results/s35/wheels/wheels_paired.py $A2 $G/rows/val14_visible_raw_g_seed2.csv
} > $G/decision_val.md
cat $G/decision_val.md
