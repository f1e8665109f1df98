#!/bin/bash
# Session 36: candidate R of rule.md, both seeds at one thread each, then the validation rows;
# resumable: rerun it. The rule's tables: decide.sh val|test.
cd "$(dirname "$0")/../../../.."
D=docs/results/s36/band_floor
source docs/results/s36/band_lib.sh
fetch_parent bbf6fd8 online_landau runs/s36/parent || exit 1
train r_seed1 & train r_seed2 & wait
val_rows r_seed1 & val_rows r_seed2 & wait
