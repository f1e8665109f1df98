#!/bin/bash
# Session 28: the shipped recipe from scratch on the set with ufoai-data's five cars (rule:
# ufoai_scratch_rule.md), seeds 1 and 2 side by side at one thread each. Resumable: rerun it.
# NICE=19 runs them below everything else (session 28 ran a fresh-clone CI beside them).
cd "$(dirname "$0")/../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
docs/results/s28/data_ufo.sh || exit 1
for s in 1 2; do
  nice -n "${NICE:-0}" $B train --resume \
    --config docs/results/s28/seeds512_splice_ufo_landau_visible_mirrorenc_swa_seed$s.yaml \
    >> runs/s28/train_ufo_scratch_seed$s.log 2>&1 &
done
wait
