#!/bin/bash
# Session 36: rule.md's tables, Q against P (the shipped model's runs, whose rows are P's own).
# Usage: decide.sh val (criteria 1-3) | decide.sh test (criterion 4: Q's test views first).
cd "$(dirname "$0")/../../../.."
D=docs/results/s36/band_weight
S=s36
source docs/results/s36/band_lib.sh
against_p q "${1:-val}"
