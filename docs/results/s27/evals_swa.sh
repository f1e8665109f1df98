#!/bin/bash
# Session 27: the weight-averaged runs (swa1, swa2) and their last weights (last1, last2: the
# control) against the mirror encoder at step 20,000 (mirror1, mirror2; seed 2 is the shipped
# model), rows committed in docs/results/s25/rows/. Folders under eval/s27/. Then the rule's
# comparison (weight_average_rule.md):
#   python3 scripts/summarize_experiment.py --compare \
#     eval/s27/val14_visible_raw_mirror1,eval/s27/val14_visible_raw_mirror2 \
#     eval/s27/val14_visible_raw_swa1,eval/s27/val14_visible_raw_swa2
#   (and last1,last2 in place of swa1,swa2: reported). Usage: evals_swa.sh [names...]
#   (default: last1 last2 swa1 swa2), THREADS=N (default 2).
cd "$(dirname "$0")/../../.."
B=build/devel/lib/lidar_completion/lidar_completion
E() { "$B" eval --threads "${THREADS:-2}" "$@" > /dev/null || echo "FAILED: eval $*"; }
R=docs/results/s25/rows
for n in mirror1 mirror2; do
  mkdir -p eval/s27/val14_visible_raw_$n && cp $R/val14_visible_raw_$n.csv eval/s27/val14_visible_raw_$n/objects.csv
done
# The control: each run's checkpoint at step 24,000 resumed without averaging saves its last
# weights.
last_model() {
  local s=$1 d=runs/seeds512_splice_landau_visible_mirrorenc_swa_last_seed$1
  if [ ! -f $d/model.pt ]; then
    mkdir -p $d && cp runs/seeds512_splice_landau_visible_mirrorenc_swa_seed$s/{checkpoint.pt,log.csv} $d/
    grep -v "^average_" config/train/seeds512_splice_landau_visible_mirrorenc_swa.yaml |
      sed -e "s#^out_dir: .*#out_dir: $d#" -e "s#^seed: .*#seed: $s#" > $d/config.yaml
    "$B" train --config $d/config.yaml --resume > $d/train.log 2>&1 || echo "FAILED: $d"
  fi
  echo $d/model.pt
}
names=("$@")
[ $# -eq 0 ] && names=(last1 last2 swa1 swa2)
for name in "${names[@]}"; do
  case $name in
    swa*) m=runs/seeds512_splice_landau_visible_mirrorenc_swa_seed${name#swa}/model.pt ;;
    last*) m=$(last_model ${name#last}) ;;
  esac
  E --model "$m" --data data/cars_val14 --split val --complete-surface visible \
    --surface-projection 0 --out eval/s27/val14_visible_raw_$name
  [[ $name == last* ]] && continue
  # Read after the decision.
  for t in mesh visible; do
    E --model "$m" --data data/cars --complete-surface $t --out eval/s27/alltest_${t}_$name
  done
  E --model "$m" --data data/cars --limit 200 --out eval/s27/proto_$name
  E --model "$m" --kitti data/kitti_sim/clear005/cars --real ../shared/data/real/pcn_demo_car.pcd \
    --bank data/cars/train/complete --out eval/s27/kitti_$name
done
