#!/usr/bin/env bash
# Installs every Debian 12 package the build, the tests and the tools need (ROS 1 from Debian's
# own packages, under /usr). Safe to run again: it only calls apt-get when something is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git clang-format catkin-lint
  libeigen3-dev libopencv-dev liboctomap-dev libbullet-dev libbullet-extras-dev libyaml-cpp-dev zlib1g-dev
  libgtest-dev libgmock-dev libbenchmark-dev libboost-graph-dev
  ros-core-dev ros-message-generation rosbash python3-rostest python3-roslaunch
  libtf2-ros-dev libtf2-eigen-dev libtf2-sensor-msgs-dev libtf2-geometry-msgs-dev
  libnodelet-dev libnodeletlib-dev libnodeletlib-tools pluginlib-dev
  libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure
  libimage-transport-dev libcv-bridge-dev libmessage-filters-dev libdiagnostic-updater-dev libdiagnostic-msgs-dev libmap-msgs-dev
  libstd-srvs-dev libnav-msgs-dev libvisualization-msgs-dev libsensor-msgs-dev libgeometry-msgs-dev
  python3-rostopic python3-rosnode python3-rosbag librosbag-dev
  python3-std-srvs python3-nav-msgs python3-sensor-msgs python3-visualization-msgs python3-geometry-msgs
  python3-diagnostic-msgs python3-map-msgs
  librviz-dev rviz xvfb
  nlohmann-json3-dev python3-numpy python3-sklearn python3-matplotlib
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
