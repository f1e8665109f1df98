#!/bin/bash
# Session 38: rule.md's tables, GQ against P (the shipped model's runs, whose rows are P's own).
# Usage: decide.sh val (criteria 1-3) | decide.sh test (criterion 4: GQ's test views first).
cd "$(dirname "$0")/../../../.."
D=docs/results/s38/gp_band_weight
S=s38
source docs/results/s36/band_lib.sh
against_p gq "${1:-val}"
