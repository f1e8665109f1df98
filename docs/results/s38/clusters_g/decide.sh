#!/bin/bash
# Session 38: rule.md's tables, GK against its controls. Usage: decide.sh val (criteria 1-2) |
# decide.sh test (criterion 3: the test drives first).
cd "$(dirname "$0")/../../../.."
D=docs/results/s38/clusters_g
S=s38
source $D/drives.sh
set=${1:-val}
drive_pair="2 5"
[ "$set" = test ] && drive_pair="3 4"
drives gk_seed1 $set $drive_pair & drives gk_seed2 $set $drive_pair & wait
drives k1 $set $drive_pair & drives k2 $set $drive_pair & wait
{
  echo "# rule.md on the $set drives ($drive_pair), the published completion, GK against its controls"
  gain $drive_pair
} > $D/decision_$set.md
cat $D/decision_$set.md
