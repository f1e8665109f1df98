#!/bin/bash
# Session 36: candidate Q of rule.md, both seeds at one thread each, then the validation rows;
# resumable: rerun it. The rule's tables: decide.sh val|test.
cd "$(dirname "$0")/../../../.."
D=docs/results/s36/band_weight
source docs/results/s36/band_lib.sh
fetch_parent bbf6fd8 online_landau runs/s36/parent || exit 1
train q_seed1 & train q_seed2 & wait
val_rows q_seed1 & val_rows q_seed2 & wait
