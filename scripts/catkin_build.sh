#!/usr/bin/env bash
# Builds the package inside a catkin workspace (ROS from Debian, in /usr) and runs its tests.
# Usage: scripts/catkin_build.sh [WORKSPACE_DIR]   (default build/.catkin_ws: a dot-folder, which
#   roslaunch's and rosrun's file search skips, so `roslaunch haptic_exploration <file>` does not
#   walk into the workspace's link back to this checkout)
#   HAPTIC_EXPLORATION_CATKIN_TESTS=run    (default, what CI does) build the gtests and rostests
#                                          and run them with ctest
#                                  =build  build them, do not run them
#                                  =off    neither (CATKIN_ENABLE_TESTING=OFF): the nodes only,
#                                          what scripts/demo.sh needs
#   HAPTIC_EXPLORATION_CATKIN_CMAKE_ARGS   more CMake arguments (scripts/catkin_sanitize.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
root=$(pwd)
ws=${1:-$root/build/.catkin_ws}
tests=${HAPTIC_EXPLORATION_CATKIN_TESTS:-run}
case "$tests" in
  run|build) enable_testing=ON ;;
  off) enable_testing=OFF ;;
  *) echo "catkin_build: HAPTIC_EXPLORATION_CATKIN_TESTS must be run, build or off, got '$tests'" >&2
     exit 2 ;;
esac
mkdir -p "$ws/src"
ln -sfn "$root" "$ws/src/haptic_exploration"
# What catkin_init_workspace does: the workspace top level is catkin's toplevel.cmake.
ln -sfn /usr/share/catkin/cmake/toplevel.cmake "$ws/src/CMakeLists.txt"
cmake -S "$ws/src" -B "$ws/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCATKIN_DEVEL_PREFIX="$ws/devel" \
  -DCATKIN_ENABLE_TESTING=$enable_testing -DHAPTIC_EXPLORATION_BUILD_BENCH=OFF \
  -DHAPTIC_EXPLORATION_BUILD_TESTS=OFF -DHAPTIC_EXPLORATION_BUILD_TOOLS=OFF \
  -DHAPTIC_EXPLORATION_WERROR=${HAPTIC_EXPLORATION_WERROR:-ON} ${HAPTIC_EXPLORATION_CATKIN_CMAKE_ARGS:-}
cmake --build "$ws/build" -j "$HAPTIC_EXPLORATION_JOBS"
if [ "$tests" = run ]; then
  (cd "$ws/build" && ctest --output-on-failure --no-tests=ignore)
fi
