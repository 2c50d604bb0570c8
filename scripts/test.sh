#!/usr/bin/env bash
# Installs what is needed, then builds and runs every test: the ROS-free core (plain CMake), the
# installed CMake package through examples/consumer, an ASan+UBSan build of the unit tests, and
# the catkin build of the whole package with its rostests.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
bash scripts/install_deps.sh

root=$(pwd)
build=${HAPTIC_EXPLORATION_BUILD_DIR:-$root/build}
jobs=$HAPTIC_EXPLORATION_JOBS
start=$(date +%s)
stage() { echo; echo "=== [$(( $(date +%s) - start ))s] $*"; }
log=$(mktemp)
trap 'rm -f "$log"' EXIT
# Runs ctest in a build dir, keeping its summary for the closing line.
run_ctest() { (cd "$1" && shift && ctest --output-on-failure "$@") 2>&1 | tee -a "$log"; }

stage "style: clang-format (Debian's) on every C++ file, catkin_lint on the package"
git ls-files '*.cpp' '*.hpp' '*.h' | xargs clang-format --dry-run --Werror
ROS_DISTRO=${ROS_DISTRO:-noetic} catkin_lint --offline -q .

stage "core without ROS: configure, build, unit tests"
cmake -S . -B "$build/core" -G Ninja -DCMAKE_DISABLE_FIND_PACKAGE_catkin=ON \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$build/install" -DHAPTIC_EXPLORATION_WERROR=ON
cmake --build "$build/core" -j "$jobs"
run_ctest "$build/core" -j "$jobs"

stage "core-only build: Eigen, OpenCV, OctoMap and yaml-cpp are all it needs"
cmake -S . -B "$build/core_only" -G Ninja -DCMAKE_DISABLE_FIND_PACKAGE_catkin=ON \
  -DCMAKE_BUILD_TYPE=Release -DHAPTIC_EXPLORATION_WERROR=ON \
  -DHAPTIC_EXPLORATION_BUILD_SIM=OFF -DHAPTIC_EXPLORATION_BUILD_TOOLS=OFF \
  -DHAPTIC_EXPLORATION_BUILD_TESTS=OFF -DHAPTIC_EXPLORATION_BUILD_BENCH=OFF \
  -DCMAKE_DISABLE_FIND_PACKAGE_Bullet=ON -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON > /dev/null
cmake --build "$build/core_only" -j "$jobs"

stage "installed CMake package: install, then build and run examples/consumer against it"
rm -rf "$build/install"
cmake --install "$build/core" > /dev/null
cmake -S examples/consumer -B "$build/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$build/install"
cmake --build "$build/consumer" -j "$jobs"
"$build/consumer/consumer"
# Installed tools run from <prefix>/bin as they are (RPATH, no LD_LIBRARY_PATH or ldconfig).
env -u LD_LIBRARY_PATH "$build/install/bin/haptic_exploration_mission" --help > /dev/null

# Without -Werror: GCC's -Wmaybe-uninitialized reports false positives in instrumented code
# (e.g. inside libstdc++'s std::regex); the Release builds above and below keep -Werror.
stage "sanitizers: ASan + UBSan build of the unit tests"
cmake -S . -B "$build/asan" -G Ninja -DCMAKE_DISABLE_FIND_PACKAGE_catkin=ON \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHAPTIC_EXPLORATION_SANITIZE=ON \
  -DHAPTIC_EXPLORATION_BUILD_BENCH=OFF -DHAPTIC_EXPLORATION_BUILD_TOOLS=OFF
cmake --build "$build/asan" -j "$jobs"
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 run_ctest "$build/asan" -j "$jobs"

stage "catkin: the package inside a catkin workspace"
bash scripts/catkin_build.sh "$build/.catkin_ws" 2>&1 | tee -a "$log"

# One closing line over all the ctest runs above (each of which already failed the script on error).
passed=0; failed=0
while read -r total_failed total; do
  passed=$((passed + total - total_failed)); failed=$((failed + total_failed))
done < <(sed -n 's/.*tests passed, \([0-9]*\) tests failed out of \([0-9]*\).*/\1 \2/p' "$log")
stage "done"
echo "tests: $passed passed, $failed failed"
