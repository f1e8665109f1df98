#!/bin/bash
# Session 27: weight averaging (rule: weight_average_rule.md). The two mirror-encoder runs
# (seed 2 is the shipped model) continued from their step-20,000 checkpoints, side by side at
# one thread each. Resumable: rerun it. On a fresh machine the step-20,000 checkpoints are those
# of config/train/seeds512_splice_landau_visible_mirrorenc.yaml's two seeds (retrain them, or
# copy the run folders from the machine that has them).
cd "$(dirname "$0")/../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
mkdir -p runs/s27
for s in 1 2; do
  d=runs/seeds512_splice_landau_visible_mirrorenc_swa_seed$s
  if [ ! -f $d/checkpoint.pt ]; then
    mkdir -p $d && cp runs/seeds512_splice_landau_visible_mirrorenc_seed$s/{checkpoint.pt,log.csv} $d/
  fi
done
$B train --config config/train/seeds512_splice_landau_visible_mirrorenc_swa.yaml --resume >> runs/s27/train_swa_seed1.log 2>&1 &
$B train --config docs/results/s27/seeds512_splice_landau_visible_mirrorenc_swa_seed2.yaml --resume >> runs/s27/train_swa_seed2.log 2>&1 &
wait
