#!/bin/bash
# Session 33: the two fine-tunes of trigger_rule.md side by side at one thread each, after the
# data set; resumable: rerun it. Then the rule's validation rows.
cd "$(dirname "$0")/../../.."
export OPENBLAS_THREAD_TIMEOUT=12 OMP_WAIT_POLICY=PASSIVE
B=build/devel/lib/lidar_completion/lidar_completion
docs/results/s33/data_tr.sh || exit 1
for s in 1 2; do
  $B train --config docs/results/s33/finetune_tr_seed$s.yaml --resume \
    >> runs/s33/train_tr_seed$s.log 2>&1 &
done
wait
for s in 1 2; do
  [ -f eval/s33/val14_visible_raw_t$s/objects.csv ] ||
    EVAL_ROOT=eval/s33 scripts/eval_sets runs/s33/finetune_tr_seed$s/model.pt t$s val
done
