#!/usr/bin/env bash
# Installs what is needed, builds the tools, and runs the main job: the simulated escape mission
# in arena_indoor, headless and in one process (haptic_exploration_mission, no roscore), in the
# proposed mode and in the paper's baseline. Reports and figures go to out/escape_mission/.
#   usage: scripts/demo.sh [OUT_DIR] [SEED] [MAX_SIM_TIME_S]
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
bash scripts/install_deps.sh
build=${HAPTIC_EXPLORATION_BUILD_DIR:-$(pwd)/build}
out=${1:-out/escape_mission}
seed=${2:-1}
max_time=${3:-2400}
cmake -S . -B "$build/core" -G Ninja -DCMAKE_DISABLE_FIND_PACKAGE_catkin=ON -DCMAKE_BUILD_TYPE=Release
cmake --build "$build/core" -j "$HAPTIC_EXPLORATION_JOBS" --target haptic_exploration_mission
for mode in proposed baseline; do
  "$build/core/bin/haptic_exploration_mission" --world arena_indoor --mode "$mode" --seed "$seed" \
    --max-sim-time "$max_time" --out "$out/$mode"
done
echo "reports and figures written to $out/proposed/ and $out/baseline/"
