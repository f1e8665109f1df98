#!/bin/bash
# Session 31: the rule's measures (merged_views_rule.md) for the shipped model and the four
# fine-tunes, then the comparisons. Records and tables go to docs/results/s31/, eval folders to
# eval/s31/. Run from anywhere after chain.sh has finished; about 35 minutes on 2 cores.
# Usage: evals.sh [val|after]  (after: the test drives, read after the decision)
set -e
cd "$(dirname "$0")/../../.."
T=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s31
declare -A MODEL=([shipped]=models/online_landau.pt)
for arm in merged control; do
  for s in 1 2; do MODEL[${arm:0:1}$s]=runs/s31/finetune_${arm}_seed$s/model.pt; done
done
G() { python3 scripts/track_gain.py "$@"; }
if [ "${1:-val}" = val ]; then
  # The shipped model's records are session 30's (val_{2,5}_v0.15_m256.csv): rerun here on drive
  # 2, they were the same bit for bit, so drive 5's was copied.
  for n in shipped m1 m2 c1 c2; do
    for S in 2 5; do
      [ -f $R/val_${S}_$n.csv ] || $T track-eval --model ${MODEL[$n]} --source all --split val \
        --frames 50 --seed $S --records $R/val_${S}_$n.csv > $R/val_${S}_$n.json
    done
  done
  V() { echo "$R/val_2_$1.csv,$R/val_5_$1.csv"; }
  {
    echo "# Session 31: validation drives 2 and 5, node defaults (merged_views_rule.md)"
    echo; echo "## (1) accumulated: M (m1, m2) against the shipped model"
    G --base $(V shipped) --new $(V m1) --new $(V m2)
    echo; echo "## Guard: the sweep alone, M against the shipped model"
    G --base $(V shipped) --new $(V m1) --new $(V m2) --column single
    echo; echo "## Control: accumulated, C (c1, c2) against the shipped model"
    G --base $(V shipped) --new $(V c1) --new $(V c2)
    echo; echo "## Control: the sweep alone, C against the shipped model"
    G --base $(V shipped) --new $(V c1) --new $(V c2) --column single
    echo; echo "## M (m1, m2) against C (c1, c2), accumulated"
    G --base $(V c1) --base $(V c2) --new $(V m1) --new $(V m2)
    echo; echo "## Each seed alone against the shipped model, accumulated"
    for n in m1 m2 c1 c2; do echo; echo "### $n"; G --base $(V shipped) --new $(V $n) | sed -n 3,5p; done
  } > $R/decision_val.md
  mkdir -p eval/s31/val14_visible_raw_shipped
  cp docs/results/s28/rows/val14_visible_raw_ufo2.csv eval/s31/val14_visible_raw_shipped/objects.csv
  for n in m1 m2 c1 c2; do
    [ -f eval/s31/val14_visible_raw_$n/objects.csv ] || EVAL_ROOT=eval/s31 scripts/eval_sets ${MODEL[$n]} $n val
  done
  for arm in m c; do
    python3 scripts/summarize_experiment.py --compare \
      eval/s31/val14_visible_raw_shipped,eval/s31/val14_visible_raw_shipped \
      eval/s31/val14_visible_raw_${arm}1,eval/s31/val14_visible_raw_${arm}2 > $R/compare_val14_$arm.md
  done
else
  for n in shipped "$2"; do
    for S in 3 4; do
      [ -f $R/test_${S}_$n.csv ] || $T track-eval --model ${MODEL[$n]} --split test --frames 50 \
        --seed $S --records $R/test_${S}_$n.csv > $R/test_${S}_$n.json
    done
  done
  G --base $R/test_3_shipped.csv,$R/test_4_shipped.csv --new $R/test_3_$2.csv,$R/test_4_$2.csv > $R/after_test_$2.md
  # The single-view sets read after (data/cars and data/kitti_sim: scripts/common.sh's
  # lc_datasets), against session 28's rows of the shipped model.
  EVAL_ROOT=eval/s31 scripts/eval_sets ${MODEL[$2]} $2 after
  for set in alltest_mesh alltest_visible proto kitti; do
    mkdir -p eval/s31/${set}_shipped
    cp docs/results/s28/rows/${set}_ufo2.csv eval/s31/${set}_shipped/objects.csv
    python3 scripts/summarize_experiment.py --compare eval/s31/${set}_shipped eval/s31/${set}_$2 \
      > $R/after_${set}_$2.md
  done
fi
