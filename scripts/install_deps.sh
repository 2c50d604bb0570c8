#!/usr/bin/env bash
# Installs every Debian 12 package the build, the tests and the tools need (ROS 1 from Debian's
# own packages, under /usr). Safe to run again: it only calls apt-get when something is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git
  libeigen3-dev libopencv-dev liboctomap-dev libbullet-dev libbullet-extras-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev libbenchmark-dev libboost-graph-dev
  ros-core-dev ros-message-generation rosbash python3-rostest python3-roslaunch
  libtf2-ros-dev libtf2-eigen-dev libnodelet-dev librviz-dev
  libdynamic-reconfigure-config-init-mutex-dev
  python3-numpy python3-sklearn python3-matplotlib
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
