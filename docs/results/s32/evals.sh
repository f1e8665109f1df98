#!/bin/bash
# Session 32: the cluster path with the box tracker (cluster_tracking_rule.md). Records and
# tables go to docs/results/s32/. About 3 minutes per pair of drives on 2 cores.
# Usage: evals.sh [val|test|world|parked|parked_test]  (test: drives 3 and 4, read after the
# decisions; world: validation drives tracked in the world frame, the segmenter's
# ~tracking/frame; parked, parked_test: also parked tracks accumulated in the world frame, the
# rule's addendum)
set -e
cd "$(dirname "$0")/../../.."
T=build/devel/lib/lidar_completion/lidar_completion
R=docs/results/s32
run() {  # name seed split [flags]
  local name=$1 seed=$2 split=$3; shift 3
  OMP_WAIT_POLICY=PASSIVE $T track-eval --model models/online_landau_clusters.pt --boxes clusters \
    --clutter --source all --split $split --frames 50 --seed $seed --records $R/$name.csv "$@" \
    > $R/$name.json 2> /dev/null
}
G() { python3 scripts/track_gain.py "$@"; }
case "${1:-val}" in
  val) run val_2 2 val & run val_5 5 val; wait; F="$R/val_2.csv $R/val_5.csv" ;;
  test) run test_3 3 test & run test_4 4 test; wait; F="$R/test_3.csv $R/test_4.csv" ;;
  world) run world_2 2 val --tracking-world-frame & run world_5 5 val --tracking-world-frame; wait
    F="$R/world_2.csv $R/world_5.csv" ;;
  parked) P="--tracking-world-frame --fixed-frame --parked-only"
    run parked_2 2 val $P & run parked_5 5 val $P; wait; F="$R/parked_2.csv $R/parked_5.csv" ;;
  parked_test) P="--tracking-world-frame --fixed-frame --parked-only"
    run parked_3 3 test $P & run parked_4 4 test $P; wait; F="$R/parked_3.csv $R/parked_4.csv" ;;
esac
{
  echo "# Session 32, the cluster path with the box tracker: ${1:-val} ($F)"
  echo; echo "## (1) S against A: the tracker's box against the segmenter's, the sweep alone"
  G $F --pair single,tracked_box
  echo; echo "## (2) B against S: accumulated against the sweep alone, the tracker's box"
  G $F --pair tracked_box,accumulated
  echo; echo "## B against A"
  G $F --pair single,accumulated
} > $R/decision_${1:-val}.md
