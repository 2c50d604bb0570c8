#!/usr/bin/env bash
# Installs what is needed, builds the package in a catkin workspace, and runs the main job: the
# simulated escape mission in arena_indoor through ROS (`roslaunch haptic_exploration
# escape_mission.launch`, headless, as fast as the CPU allows), in the proposed mode
# (learning:=true) and in the paper's baseline (learning:=false). Each run starts its own roscore
# (roslaunch does, on a free port), ends on its own when the mission ends, and leaves report.json
# and the PNG figures in OUT_DIR/proposed/ and OUT_DIR/baseline/ (its console in OUT_DIR/<mode>.log),
# and both are compared in OUT_DIR/comparison.md and comparison.png.
#   usage: scripts/demo.sh [--no-ros] [OUT_DIR] [SEED] [MAX_SIM_TIME_S]
#   --no-ros: the same missions headless in one process without ROS (haptic_exploration_mission,
#             plain CMake build of the core and the tools), same report and figures.
# Defaults: OUT_DIR out/escape_mission, SEED 1, MAX_SIM_TIME_S 2400.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
use_ros=true
if [ "${1:-}" = "--no-ros" ]; then
  use_ros=false
  shift
fi
bash scripts/install_deps.sh
build=${HAPTIC_EXPLORATION_BUILD_DIR:-$(pwd)/build}
out=${1:-out/escape_mission}
seed=${2:-1}
max_time=${3:-2400}
mkdir -p "$out"
out=$(cd "$out" && pwd)

if ! $use_ros; then
  cmake -S . -B "$build/core" -G Ninja -DCMAKE_DISABLE_FIND_PACKAGE_catkin=ON -DCMAKE_BUILD_TYPE=Release
  cmake --build "$build/core" -j "$HAPTIC_EXPLORATION_JOBS" --target haptic_exploration_mission
  for mode in proposed baseline; do
    "$build/core/bin/haptic_exploration_mission" --world arena_indoor --mode "$mode" --seed "$seed" \
      --max-sim-time "$max_time" --out "$out/$mode"
  done
  /usr/bin/python3 scripts/compare_missions.py --reports "$out/proposed" "$out/baseline" --out "$out"
  echo "reports and figures written to $out/proposed/ and $out/baseline/"
  exit 0
fi

# The workspace's folder name starts with a dot: roslaunch and rosrun look for files by walking
# the package folder (following links) but skip dot-folders, so they do not walk into the
# workspace's link back to this checkout.
ws=${HAPTIC_EXPLORATION_CATKIN_WS:-$build/.catkin_ws}
HAPTIC_EXPLORATION_CATKIN_TESTS=off bash scripts/catkin_build.sh "$ws"
set +u  # catkin's setup scripts read unset variables
source "$ws/devel/setup.bash"
set -u
export ROSCONSOLE_STDOUT_LINE_BUFFERED=1  # the nodes' progress lines as they come, through the pipe
# A free port for each run's own master, so a roscore already running is left alone.
free_port() { /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("", 0)); print(s.getsockname()[1])'; }
launch=$(rospack find haptic_exploration)/launch/escape_mission.launch
for mode in proposed baseline; do
  learning=true
  [ "$mode" = baseline ] && learning=false
  rm -rf "${out:?}/$mode"
  port=$(free_port)
  echo "=== $mode: roslaunch haptic_exploration escape_mission.launch learning:=$learning seed:=$seed" \
       "max_sim_time_s:=$max_time report_dir:=$out/$mode  (roscore on port $port)"
  start=$(date +%s)
  # = `roslaunch haptic_exploration escape_mission.launch`, by path: a workspace that someone put
  # inside the checkout without a dot would make the package-relative form ambiguous.
  ROS_MASTER_URI=http://localhost:$port roslaunch -p "$port" "$launch" \
    learning:=$learning seed:="$seed" max_sim_time_s:="$max_time" report_dir:="$out/$mode" \
    2>&1 | tee "$out/$mode.log" | grep --line-buffered -E "mission: |mission over|ERROR|FATAL" || true
  if [ ! -f "$out/$mode/report.json" ]; then
    echo "demo: the $mode mission left no report (see $out/$mode.log)" >&2
    exit 1
  fi
  echo "=== $mode: done in $(( $(date +%s) - start )) s wall"
done
# One table of both runs (comparison.md) and their explored area vs time (comparison.png).
/usr/bin/python3 scripts/compare_missions.py --reports "$out/proposed" "$out/baseline" --out "$out"
echo "reports and figures written to $out/proposed/ and $out/baseline/"
