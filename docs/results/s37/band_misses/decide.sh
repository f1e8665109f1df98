#!/bin/bash
# Session 37: rule.md's tables, S against P (the shipped model's runs, whose rows are P's own).
# Usage: decide.sh val (criteria 1-3) | decide.sh test (criterion 4: S's test views first).
cd "$(dirname "$0")/../../../.."
D=docs/results/s37/band_misses
S=s37
source docs/results/s36/band_lib.sh
against_p s "${1:-val}"
