#!/bin/bash
# Session 28: session 27's weight-averaging continuation on the set with UFO:AI's five cars
# (rule: ufoai_rule.md). Both mirror-encoder runs continue from their step-20,000 checkpoints,
# side by side at one thread each; resumable: rerun it. The data set is made first if missing.
# On a fresh machine the step-20,000 checkpoints are those of
# config/train/seeds512_splice_landau_visible_mirrorenc.yaml's two seeds.
cd "$(dirname "$0")/../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
docs/results/s28/data_ufo.sh || exit 1
for s in 1 2; do
  d=runs/seeds512_splice_landau_visible_mirrorenc_swa_ufo_seed$s
  if [ ! -f $d/checkpoint.pt ]; then
    mkdir -p $d && cp runs/seeds512_splice_landau_visible_mirrorenc_seed$s/{checkpoint.pt,log.csv} $d/
  fi
  $B train --config docs/results/s28/seeds512_splice_landau_visible_mirrorenc_swa_ufo_seed$s.yaml \
    --resume >> runs/s28/train_ufo_seed$s.log 2>&1 &
done
wait
