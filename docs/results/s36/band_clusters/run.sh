#!/bin/bash
# Session 36: candidate CP of rule.md (both seeds, one thread each), then the validation drives
# and validation views of CP and of the controls; resumable: rerun it. Tables: decide.sh val|test.
cd "$(dirname "$0")/../../../.."
D=docs/results/s36/band_clusters
source docs/results/s36/band_lib.sh
source $D/drives.sh
fetch_parent c577bf0 online_landau_clusters runs/s36/parent_clusters || exit 1
train cp_seed1 & train cp_seed2 & wait
for s in 1 2; do  # step 1: the same batch and weights as session 33's runs (coarse, fine)
  echo "seed $s step 1 coarse,fine: CP $(sed -n 2p runs/s36/band_cp_seed$s/log.csv | cut -d, -f3,4)," \
    "session 33 $(sed -n 2p runs/s33/finetune_clusters_seed$s/log.csv | cut -d, -f3,4)"
done | tee $D/start_check.txt
drives cp_seed1 val 2 5 & drives cp_seed2 val 2 5 & wait
drives k1 val 2 5 & drives k2 val 2 5 & wait
val_rows cp_seed1 & val_rows cp_seed2 & wait
val_rows k1 $(model k1) & val_rows k2 $(model k2) & wait
