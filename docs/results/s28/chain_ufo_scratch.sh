#!/bin/bash
# Session 28: the shipped recipe from scratch on the set with ufoai-data's five cars (rule:
# ufoai_scratch_rule.md), seeds 1 and 2 side by side at one thread each. Resumable: rerun it.
# NICE=19 runs them below everything else (session 28 ran a fresh-clone CI beside them).
cd "$(dirname "$0")/../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
mkdir -p runs/s28
if [ ! -f data/cars_splice_ufo/index.json ]; then
  $B dataset --out data/cars_splice_ufo --source flightgear torcs opencity ufoai \
    --views-per-mesh 64 --variants-per-mesh 31 --views-per-variant 16 --seed 1 --threads 2 \
    --aug-splice 0.5 > runs/s28/dataset_ufo.log 2>&1 || exit 1
fi
for s in 1 2; do
  nice -n "${NICE:-0}" $B train --resume \
    --config docs/results/s28/seeds512_splice_ufo_landau_visible_mirrorenc_swa_seed$s.yaml \
    >> runs/s28/train_ufo_scratch_seed$s.log 2>&1 &
done
wait
