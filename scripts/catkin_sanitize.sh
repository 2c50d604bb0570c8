#!/usr/bin/env bash
# Builds the catkin workspace with AddressSanitizer + UBSan (build/.catkin_asan) and runs its
# gtests and rostests under them. The nodelets load into Debian's uninstrumented nodelet manager
# (/usr/lib/nodelet/nodelet), so the sanitizer runtimes are preloaded into every process the tests
# start; leak detection is off (Python, roscpp and log4cxx keep their allocations to exit), any
# other report ends the process and fails its test. Usage: scripts/catkin_sanitize.sh [WS_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
ws=${1:-$(pwd)/build/.catkin_asan}
# Without -Werror: GCC's -Wmaybe-uninitialized reports false positives in instrumented code.
HAPTIC_EXPLORATION_WERROR=OFF HAPTIC_EXPLORATION_CATKIN_TESTS=build \
  HAPTIC_EXPLORATION_CATKIN_CMAKE_ARGS="-DHAPTIC_EXPLORATION_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo" \
  bash scripts/catkin_build.sh "$ws"
LD_PRELOAD="$(gcc -print-file-name=libasan.so) $(gcc -print-file-name=libubsan.so)"
export LD_PRELOAD
export ASAN_OPTIONS=detect_leaks=0:halt_on_error=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd "$ws/build" && ctest --output-on-failure --no-tests=ignore)
