#!/bin/bash
# Session 38: candidate GK of rule.md: both seeds' two stages at one thread each, then the
# validation drives of GK and of its controls; resumable: rerun it. Tables: decide.sh val|test.
cd "$(dirname "$0")/../../../.."
D=docs/results/s38/clusters_g
S=s38
source $D/drives.sh
fetch_parent 04781be online_landau_clusters runs/s38/parent_k1 || exit 1
[ -f runs/s33/finetune_clusters_seed2/model.pt ] || { echo "no control K2 (runs/s33)"; exit 1; }
stages() {
  $B train --config $D/scratch_gk_seed$1.yaml --resume >> runs/s38/gk_scratch_seed$1.log 2>&1 &&
    $B train --config $D/continue_gk_seed$1.yaml --resume >> runs/s38/gk_seed$1.log 2>&1
}
stages 1 & stages 2 & wait
drives gk_seed1 val 2 5 & drives gk_seed2 val 2 5 & wait
drives k1 val 2 5 & drives k2 val 2 5 & wait
