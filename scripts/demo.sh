#!/usr/bin/env bash
# Installs what is needed, builds the tools, and runs the main job: the map demo, which fuses a
# synthetic RGB-D sweep of a small arena and writes Fig. 3a-b style PNGs to out/map_demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
bash scripts/install_deps.sh
build=${HAPTIC_EXPLORATION_BUILD_DIR:-$(pwd)/build}
cmake -S . -B "$build/core" -G Ninja -DCMAKE_DISABLE_FIND_PACKAGE_catkin=ON -DCMAKE_BUILD_TYPE=Release
cmake --build "$build/core" -j "$HAPTIC_EXPLORATION_JOBS" --target haptic_exploration_map_demo
out=${1:-out/map_demo}
"$build/core/bin/haptic_exploration_map_demo" --out "$out"
echo "figures written to $out/"
