#!/usr/bin/env bash
# Installs every Debian package pro_dueling needs (idempotent) and builds the
# release binaries. Run as root on Debian 12: `bash scripts/setup.sh`.
# Set PRO_DUELING_SKIP_BUILD=1 to install packages only.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

packages=(
  # ROS 1 core, tools and the message definitions we generate Rust types from
  ros-core python3-rostest rosbash python3-rosnode python3-rostopic python3-rosservice
  python3-roslaunch python3-rosparam python3-rosmsg python3-genpy
  ros-geometry-msgs ros-sensor-msgs ros-nav-msgs ros-std-msgs ros-std-srvs
  ros-tf2-msgs ros-visualization-msgs ros-rosgraph-msgs
  python3-geometry-msgs python3-sensor-msgs python3-nav-msgs python3-std-msgs
  python3-std-srvs python3-tf2-msgs python3-visualization-msgs python3-rosgraph-msgs
  # catkin workspaces (tests/catkin_workspace.sh): catkin_make, rostest's
  # CMake macros (add_rostest), catkin-tools (catkin build), catkin_lint
  catkin librostest-dev catkin-tools catkin-lint
  # physics, robot description tools, visualisation, off-screen screenshots
  libbullet-dev pkg-config g++ liburdfdom-tools rviz xvfb imagemagick
  # fonts for plot labels
  fonts-dejavu-core libfontconfig1-dev libfreetype-dev
  # the Python learners' side (python/pro_dueling): numpy, and what gymnasium
  # needs besides itself (installed below); pip to install it
  python3-numpy python3-yaml python3-cloudpickle python3-typing-extensions python3-pip
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y --no-install-recommends "${missing[@]}"
else
  echo "setup: all Debian packages present"
fi

if [[ "${PRO_DUELING_SKIP_BUILD:-0}" != 1 ]]; then
  cd "$here"
  cargo build --release --bins
fi
# gazebo_msgs for Python (Debian has none): target/python, which
# scripts/env.sh puts on PYTHONPATH.
/usr/bin/python3 "$here/scripts/gen_gazebo_msgs.py" "$here/target/python"
# gymnasium for the gymnasium environment (python/pro_dueling/gym.py): Debian
# 12 has no package of it, so pip puts the pure-Python wheel (and its one
# dependency Debian lacks) into target/python-deps, which scripts/env.sh puts
# on PYTHONPATH: nothing outside the checkout changes. Its other dependencies
# (numpy, cloudpickle, typing-extensions) are Debian's, above.
pydeps="$here/target/python-deps"
if ! PYTHONPATH="$pydeps" /usr/bin/python3 -c 'import sys, gymnasium; sys.exit(gymnasium.__version__ != "1.3.0")' 2>/dev/null; then
  echo "setup: installing gymnasium 1.3.0 into $pydeps"
  /usr/bin/python3 -m pip install --quiet --disable-pip-version-check --root-user-action=ignore --no-deps --upgrade \
    --target "$pydeps" gymnasium==1.3.0 farama-notifications==0.0.6
fi
