#!/bin/bash
# Session 37, rule GP (rule.md): G's two runs through stage 1 (session 28's continuation) and
# stage 2 (P's), one thread each, then the validation rows. Resumable: rerun it.
cd "$(dirname "$0")/../../../.."
C=docs/results/s37/seeds2048_continued
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE THREADS=1 EVAL_ROOT=eval/s37
B=build/devel/lib/lidar_completion/lidar_completion
mkdir -p runs/s37 $C/rows
stage() {  # stage N SEED
  $B train --config $C/stage$1_seed$2.yaml --resume >> runs/s37/seeds2048_stage$1_seed$2.log 2>&1
}
seed() {
  local d=runs/s37/seeds2048_swa_ufo_seed$1
  if [ ! -f $d/checkpoint.pt ]; then
    [ -f runs/s37/seeds2048_seed$1/checkpoint.pt ] ||
      { echo "no G seed $1 checkpoint: run docs/results/s37/seeds2048/run.sh first"; return 1; }
    mkdir -p $d && cp runs/s37/seeds2048_seed$1/{checkpoint.pt,log.csv} $d/
  fi
  stage 1 $1 && stage 2 $1 || return 1
  [ -f eval/s37/val14_visible_raw_gp_seed$1/objects.csv ] ||
    scripts/eval_sets runs/s37/seeds2048_p_seed$1/model.pt gp_seed$1 val > /dev/null || return 1
  cp eval/s37/val14_visible_raw_gp_seed$1/objects.csv $C/rows/val14_visible_raw_gp_seed$1.csv
}
seed 1 & seed 2 & wait
