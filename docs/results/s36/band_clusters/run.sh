#!/bin/bash
# Session 36: candidate CP of rule.md (both seeds, one thread each), then the validation drives
# and validation views of CP and of the controls; resumable: rerun it. Tables: decide.sh val|test.
cd "$(dirname "$0")/../../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE THREADS=1 EVAL_ROOT=eval/s36
B=build/devel/lib/lidar_completion/lidar_completion
D=docs/results/s36/band_clusters
mkdir -p runs/s36/parent_clusters eval/s36
for ext in pt yaml; do
  f=runs/s36/parent_clusters/online_landau_clusters.$ext
  [ -f $f ] || git show c577bf0:models/online_landau_clusters.$ext > $f || exit 1
done
train() { $B train --config $D/finetune_$1.yaml --resume >> runs/s36/band_$1.log 2>&1; }
train cp_seed1 & train cp_seed2 & wait
for s in 1 2; do  # step 1: the same batch and weights as session 33's runs (coarse, fine)
  echo "seed $s step 1 coarse,fine: CP $(sed -n 2p runs/s36/band_cp_seed$s/log.csv | cut -d, -f3,4)," \
    "session 33 $(sed -n 2p runs/s33/finetune_clusters_seed$s/log.csv | cut -d, -f3,4)"
done | tee $D/start_check.txt
model() {
  case $1 in
    k1) echo models/online_landau_clusters.pt ;;
    k2) echo runs/s33/finetune_clusters_seed2/model.pt ;;
    *) echo runs/s36/band_$1/model.pt ;;
  esac
}
P="--clutter --source all --frames 50 --tracking-world-frame --fixed-frame --parked-only"
P="$P --boxes clusters --max-accumulated 2048"
drives() {  # name split drive...
  local name=$1 split=$2
  shift 2
  for d in "$@"; do
    [ -f $D/rows/drive_${d}_$name.csv ] ||
      $B track-eval --model $(model $name) $P --split $split --seed $d \
        --records $D/rows/drive_${d}_$name.csv > $D/rows/drive_${d}_$name.json 2> /dev/null
  done
}
views() {
  [ -f eval/s36/val14_visible_raw_$1/objects.csv ] ||
    scripts/eval_sets $(model $1) $1 val > /dev/null || return 1
  cp eval/s36/val14_visible_raw_$1/objects.csv $D/rows/val14_visible_raw_$1.csv
}
drives cp_seed1 val 2 5 & drives cp_seed2 val 2 5 & wait
drives k1 val 2 5 & drives k2 val 2 5 & wait
views cp_seed1 & views cp_seed2 & wait
views k1 & views k2 & wait
