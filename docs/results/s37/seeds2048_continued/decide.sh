#!/bin/bash
# Session 37, rule GP's tables: decide.sh val (criteria 1-3) | decide.sh test (criterion 4,
# GP's test views evaluated first). A = P (the shipped model's runs), B = GP.
cd "$(dirname "$0")/../../../.."
D=docs/results/s37/seeds2048_continued
S=s37
source docs/results/s36/band_lib.sh
set=${1:-val}
if [ "$set" = test ]; then  # GP's runs are not in band_lib's folders: name their models
  test_rows gp_seed1 runs/s37/seeds2048_p_seed1/model.pt &
  test_rows gp_seed2 runs/s37/seeds2048_p_seed2/model.pt &
  wait
fi
against_p gp "$set"
