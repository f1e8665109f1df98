#!/bin/bash
# Session 37: candidate S of rule.md, both seeds at one thread each, a check of step 1 against P,
# then the validation rows; resumable: rerun it. The rule's tables: decide.sh val|test.
cd "$(dirname "$0")/../../../.."
D=docs/results/s37/band_misses
S=s37
source docs/results/s36/band_lib.sh
fetch_parent bbf6fd8 online_landau runs/s36/parent || exit 1
train s_seed1 & train s_seed2 & wait
# Step 1's coarse and fine terms (log.csv columns 3 and 4) must equal P's: the same batch and
# network, the term only added to the total. P's logs are session 36's runs (run.sh there).
for s in 1 2; do
  p=runs/s36/band_p_seed$s/log.csv
  [ -f $p ] || { echo "no $p: run docs/results/s36/band_from_parent/run.sh first"; exit 1; }
  if [ "$(sed -n 2p $p | cut -d, -f3,4)" = "$(sed -n 2p runs/$S/band_s_seed$s/log.csv | cut -d, -f3,4)" ]; then
    echo "seed $s: step 1's coarse and fine terms equal P's"
  else
    echo "seed $s: step 1 differs from P's"; exit 1
  fi
done | tee $D/start_check.txt
[ ${PIPESTATUS[0]} = 0 ] || exit 1
val_rows s_seed1 & val_rows s_seed2 & wait
