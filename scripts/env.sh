#!/usr/bin/env bash
# Source this (or prefix a command with it) to use the package from this
# checkout with Debian's ROS: `source scripts/env.sh` or
# `bash scripts/env.sh roslaunch pro_dueling train_mixed.launch`.
_pd_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
case ":${ROS_PACKAGE_PATH:-}:" in
  *":${_pd_root}:"*) ;;
  *) export ROS_PACKAGE_PATH="${_pd_root}${ROS_PACKAGE_PATH:+:${ROS_PACKAGE_PATH}}" ;;
esac
# Gazebo-style model:// lookups also search the package's models/ folder.
export GAZEBO_MODEL_PATH="${GAZEBO_MODEL_PATH:-}${GAZEBO_MODEL_PATH:+:}${_pd_root}/models"
export ROS_MASTER_URI="${ROS_MASTER_URI:-http://localhost:11311}"
export ROS_HOSTNAME="${ROS_HOSTNAME:-localhost}"
# Python: gazebo_msgs for rospy scripts (scripts/setup.sh generates it from
# msg_defs/ into target/python), the package's own module pro_dueling
# (python/: the gymnasium environment) and gymnasium (scripts/setup.sh
# installs it into target/python-deps).
for _pd_py in target/python-deps python target/python; do
  case ":${PYTHONPATH:-}:" in
    *":${_pd_root}/${_pd_py}:"*) ;;
    *) export PYTHONPATH="${_pd_root}/${_pd_py}${PYTHONPATH:+:${PYTHONPATH}}" ;;
  esac
done
unset _pd_py
# ROS's Python tools live in Debian's interpreter, not the python3 on PATH.
export ROS_PYTHON=/usr/bin/python3
if [[ "${BASH_SOURCE[0]}" == "$0" && $# -gt 0 ]]; then
  exec "$@"
fi
