#!/bin/bash
# Session 36: candidate P of rule.md (both seeds) and seed 1's control rerun, one thread each,
# then the validation rows; resumable: rerun it. The rule's tables: decide.sh.
cd "$(dirname "$0")/../../../.."
D=docs/results/s36/band_from_parent
source docs/results/s36/band_lib.sh
fetch_parent bbf6fd8 online_landau runs/s36/parent || exit 1
train p_seed1 & train c_seed1 & wait
# Session 33's shipped model (a9b5517's models/online_landau.pt), which seed 1's control reruns.
shipped33=99a1edfae2712618615261fbd0ecca7fda379874e2b345207ac45b9aafac40ad
if [ "$(sha256sum < runs/s36/band_c_seed1/model.pt | cut -c1-64)" = $shipped33 ]; then
  echo "control seed 1 rerun: bit-identical to the shipped model" | tee $D/reproduction.txt
  train p_seed2 & val_rows p_seed1 & wait
  val_rows p_seed2
else
  echo "control seed 1 rerun: differs from the shipped model; controls rerun" | tee $D/reproduction.txt
  train p_seed2 & train c_seed2 & wait
  for r in p_seed1 c_seed1 p_seed2 c_seed2; do val_rows $r; done
fi
