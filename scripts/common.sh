# Shared set-up of scripts/test and scripts/demo: install missing packages, configure, build.
# Sourced, not run. Prints what it does.
set -euo pipefail
LC_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
LC_BUILD="${LC_BUILD_DIR:-$LC_ROOT/build}"
LC_JOBS="${LC_JOBS:-2}"
# Debian's catkin needs the system python (a pyenv python3 first on PATH lacks catkin_pkg).
export PATH="/usr/bin:/bin:$PATH"
# libgomp threads that spin stall 2-thread libtorch on a 2-vCPU machine (docs/BENCHMARKS.md).
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"

lc_step() { printf '\n==> %s\n' "$*"; }

lc_setup() {
  lc_step "installing missing Debian packages (scripts/debian-packages.txt)"
  "$LC_ROOT/scripts/install-deps"
  lc_step "configuring into $LC_BUILD"
  mkdir -p "$LC_BUILD"
  cmake -S "$LC_ROOT" -B "$LC_BUILD" -DCMAKE_BUILD_TYPE=Release \
    -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 >"$LC_BUILD/configure.log" 2>&1 \
    || { cat "$LC_BUILD/configure.log"; echo "configure failed" >&2; exit 1; }
  lc_step "building with -j$LC_JOBS"
  cmake --build "$LC_BUILD" -- -j"$LC_JOBS"
  LC_BIN="$LC_BUILD/devel/lib/lidar_completion"
  export LC_BIN
}
