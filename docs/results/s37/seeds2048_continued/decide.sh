#!/bin/bash
# Session 37, rule GP's tables: decide.sh val (criteria 1-3) | decide.sh test (criterion 4,
# GP's test views evaluated first). A = P (the shipped model's runs), B = GP.
cd "$(dirname "$0")/../../../.."
C=docs/results/s37/seeds2048_continued
P=docs/results/s36/band_from_parent/rows
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
set=${1:-val}
prefix=val14_visible_raw
if [ "$set" = test ]; then
  prefix=alltest_visible
  for s in 1 2; do
    [ -f eval/s37/alltest_visible_gp_seed$s/objects.csv ] ||
      $B eval --threads 1 --model runs/s37/seeds2048_p_seed$s/model.pt --data data/cars \
        --complete-surface visible --out eval/s37/alltest_visible_gp_seed$s > /dev/null 2>&1 &
  done
  wait
  for s in 1 2; do
    cp eval/s37/alltest_visible_gp_seed$s/objects.csv $C/rows/alltest_visible_gp_seed$s.csv || exit 1
  done
fi
{
  echo "# rule.md on the $set views: GP against P, both seeds pooled; then each seed"
  python3 docs/results/s35/wheels/wheels_paired.py $P/${prefix}_p_seed1.csv,$P/${prefix}_p_seed2.csv \
    $C/rows/${prefix}_gp_seed1.csv,$C/rows/${prefix}_gp_seed2.csv
  for s in 1 2; do
    python3 docs/results/s35/wheels/wheels_paired.py $P/${prefix}_p_seed$s.csv $C/rows/${prefix}_gp_seed$s.csv
  done
} > $C/decision_$set.md
cat $C/decision_$set.md
