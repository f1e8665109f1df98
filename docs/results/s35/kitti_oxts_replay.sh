#!/usr/bin/env bash
# The cluster path replayed on a bag that kitti2bag made from a drive in KITTI's raw layout, with
# and without its OXTS packets (world -> base_link), against the bag simulate-drive writes directly.
# The drive is the demo's (test split, seed 11, 40 frames); run with the tool built.
# Usage: docs/results/s35/kitti_oxts_replay.sh OUT
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../../../scripts/common.sh"
OUT=${1:?output folder}
mkdir -p "$OUT"
TOOL="$LC_BUILD/devel/lib/lidar_completion/lidar_completion"
"$TOOL" simulate-drive --out "$OUT/direct.bag" --kitti-raw "$OUT/raw/2011_09_26" --frames 40 --seed 11 --threads 2 >/dev/null
DRIVE="$OUT/raw/2011_09_26/2011_09_26_drive_0001_sync"
"$TOOL" kitti2bag --drive "$DRIVE" --out "$OUT/oxts.bag" | tee "$OUT/kitti2bag_oxts.json"
"$TOOL" kitti2bag --drive "$DRIVE" --out "$OUT/no_oxts.bag" --no-oxts | tee "$OUT/kitti2bag_no_oxts.json"
set +u
source "$LC_BUILD/devel/setup.bash"
set -u
export ROS_MASTER_URI="http://localhost:11391"
for name in direct oxts no_oxts; do
  roscore -p 11391 > "$OUT/roscore_$name.log" 2>&1 &
  core=$!
  roslaunch --wait -p 11391 lidar_completion kitti_replay.launch bag:="$OUT/$name.bag" \
    segmentation:=clusters record:="$OUT/completed_$name.bag" rate:=0.25 queue_size:=100 \
    > "$OUT/replay_$name.log" 2>&1 || true
  kill "$core"; wait "$core" 2>/dev/null || true
  sleep 1
  echo "== $name"
  /usr/bin/python3 "$LC_ROOT/scripts/demo_table.py" "$OUT/completed_$name.bag" 0 | sed -n '/^summary/,$p' | tee "$OUT/summary_$name.txt"
done
