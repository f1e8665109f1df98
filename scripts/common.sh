# Shared set-up of scripts/test and scripts/demo: install missing packages, configure, build.
# Sourced, not run. Prints what it does.
set -euo pipefail
LC_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# SANITIZE=1: ASan + UBSan build of everything in its own folder (the normal build stays as is).
LC_SANITIZE="${SANITIZE:-0}"
if [ "$LC_SANITIZE" = 1 ]; then
  LC_BUILD="${LC_BUILD_DIR:-$LC_ROOT/build-sanitize}"
  LC_CMAKE_EXTRA=(-DLC_SANITIZE=ON -DLC_BUILD_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo)
else
  LC_BUILD="${LC_BUILD_DIR:-$LC_ROOT/build}"
  LC_CMAKE_EXTRA=(-DCMAKE_BUILD_TYPE=Release)
fi
LC_JOBS="${LC_JOBS:-2}"
# Debian's catkin needs the system python (a pyenv python3 first on PATH lacks catkin_pkg).
export PATH="/usr/bin:/bin:$PATH"
# libgomp threads that spin stall 2-thread libtorch on a 2-vCPU machine (docs/BENCHMARKS.md).
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"

# For training only: OpenBLAS's idle workers spin in sched_yield for 2^28 cycles after each
# product and take the cores from libtorch's threads (the loss's k-d tree search); 2^12 lets
# them sleep at once. 2-thread training steps 7-13% faster, bit-identical losses; 2-thread
# inference 2-4% slower, so the node's launch files leave it out (docs/BENCHMARKS.md).
# OpenBLAS reads it when it loads: it must be in the environment before the process starts.
lc_training_env() { export OPENBLAS_THREAD_TIMEOUT="${OPENBLAS_THREAD_TIMEOUT:-12}"; }

lc_step() { printf '\n==> %s\n' "$*"; }

# lc_config_value CONFIG KEY: a top-level whole-number key of a training config ("" if absent).
lc_config_value() { sed -n "s/^$2: *\([0-9]*\).*/\1/p" "$1"; }

# lc_scaled_decay CONFIG STEPS: the config's lr_decay_every scaled from its steps to STEPS (>= 1),
# so a run of another budget keeps the base's schedule.
lc_scaled_decay() {
  local steps decay
  steps="$(lc_config_value "$1" steps)"; decay="$(lc_config_value "$1" lr_decay_every)"
  echo $(( $2 * decay / steps > 0 ? $2 * decay / steps : 1 ))
}

# lc_log_rows LOG OUT: what is committed of a training log.csv (its header, every 100th step
# and every validation row).
lc_log_rows() { awk -F, 'NR == 1 || $1 % 100 == 0 || ($8 + 0) > 0' "$1" > "$2"; }

lc_setup() {
  lc_step "installing missing Debian packages (scripts/debian-packages.txt)"
  "$LC_ROOT/scripts/install-deps"
  lc_step "configuring into $LC_BUILD"
  mkdir -p "$LC_BUILD"
  cmake -S "$LC_ROOT" -B "$LC_BUILD" "${LC_CMAKE_EXTRA[@]}" \
    -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 >"$LC_BUILD/configure.log" 2>&1 \
    || { cat "$LC_BUILD/configure.log"; echo "configure failed" >&2; exit 1; }
  lc_step "building with -j$LC_JOBS"
  cmake --build "$LC_BUILD" -- -j"$LC_JOBS"
  LC_BIN="$LC_BUILD/devel/lib/lidar_completion"
  export LC_BIN
}

# The data sets every training run and evaluation uses (resumable and deterministic: complete
# ones are only checked): the car set, its augmented training set and the simulated KITTI cars.
# Run from $LC_ROOT with the tool built.
lc_datasets() {
  local tool="$LC_BUILD/devel/lib/lidar_completion/lidar_completion"
  lc_step "data sets (resumable; already complete ones are only checked)"
  "$tool" dataset --out data/cars --views-per-mesh 64 --seed 1 --threads 2 >/dev/null
  "$tool" dataset --out data/cars_aug --views-per-mesh 64 --variants-per-mesh 31 --views-per-variant 16 \
    --seed 1 --threads 2 >/dev/null
  if [ ! -d data/kitti_sim/cars ]; then
    "$tool" simulate-drive --kitti-raw data/kitti_sim/2011_09_26 --frames 40 --seed 7 --threads 2 >/dev/null
    "$tool" kitti-cars --drive data/kitti_sim/2011_09_26/2011_09_26_drive_0001_sync --out data/kitti_sim/cars >/dev/null
  fi
  # The same cars without the road's returns under them (docs/RESULTS.md, "The road in the
  # track crop"): closer to PCN's released KITTI cars.
  if [ ! -d data/kitti_sim/clear005/cars ]; then
    "$tool" kitti-cars --drive data/kitti_sim/2011_09_26/2011_09_26_drive_0001_sync \
      --out data/kitti_sim/clear005/cars --ground-clearance 0.05 >/dev/null
  fi
}

# lc_evaluate MODEL OUT [THREADS]: the evaluation of every run in docs/RESULTS.md (the first 200
# test views, 200 simulated KITTI cars, the real PCN car when ../shared has it). Both evaluations
# measure the network's own points (--surface-projection 0), as every earlier row of RESULTS does,
# so that runs stay comparable; LC_SURFACE_PROJECTION=0.05 measures what the node publishes.
lc_evaluate() {
  local tool="$LC_BUILD/devel/lib/lidar_completion/lidar_completion"
  local real=()
  [ -f "$LC_ROOT/../shared/data/real/pcn_demo_car.pcd" ] && real=(--real "$LC_ROOT/../shared/data/real/pcn_demo_car.pcd")
  "$tool" eval --model "$1" --data data/cars --limit 200 --kitti data/kitti_sim/cars "${real[@]}" \
    --out "$2" --threads "${3:-2}" --surface-projection "${LC_SURFACE_PROJECTION:-0}"
}

# lc_evaluate_all MODEL OUT [THREADS [EVAL OPTIONS...]]: every test view (576, the 9 unseen cars)
# and every road-free simulated KITTI car (459; the track crop drops the road, as the node does),
# the evaluation of the later sessions' comparisons. Its KITTI rows are also named kitti:cars but
# are not the protocol's (with the road): keep OUT apart from lc_evaluate's folders.
lc_evaluate_all() {
  "$LC_BUILD/devel/lib/lidar_completion/lidar_completion" eval --model "$1" --data data/cars \
    --kitti data/kitti_sim/clear005/cars --out "$2" --threads "${3:-2}" \
    --surface-projection "${LC_SURFACE_PROJECTION:-0}" "${@:4}"
}
