# Sourced by the other scripts. Debian's ROS lives in /usr and needs Debian's python3 (with
# catkin_pkg), not a pyenv python3 that may come first on PATH.
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:${PATH}"
export PYTHON_EXECUTABLE=/usr/bin/python3
export HAPTIC_EXPLORATION_JOBS="${HAPTIC_EXPLORATION_JOBS:-2}"
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.ccache}"
# ccache (when installed): paths below the checkout are hashed relative to it, so a fresh clone in
# another folder reuses what an earlier build compiled.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(pwd)}"
export CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-true}"
