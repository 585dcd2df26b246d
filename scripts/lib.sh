#!/usr/bin/env bash
# Helpers shared by the scripts; source it: `source "$here/scripts/lib.sh"`.

# Prints a TCP port on 127.0.0.1 that is free now, for a private ROS master
# (`roscore -p`, `roslaunch -p`). The kernel picks it (bind to port 0); the
# socket is closed before the master binds it, so another process could take
# it in between: the callers start their master at once and fail loudly if
# it does not come up.
pd_free_port() {
  /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

# The start of the tests/*.sh that launch nodes: `pd_ros_test_setup NAME`
# (after setting `here` to the package folder). If pd_sim_node or
# pd_train_node of the profile (PRO_DUELING_PROFILE, default release) is not
# built, prints `NAME: 0 passed, 1 failed` and exits 1; otherwise sources
# scripts/env.sh and sets `profile` and `work`, a new folder under /tmp that
# ROS_HOME and ROS_LOG_DIR point into (the caller removes it).
pd_ros_test_setup() {
  local name="$1"
  profile="${PRO_DUELING_PROFILE:-release}"
  if [[ ! -x "$here/target/$profile/pd_sim_node" || ! -x "$here/target/$profile/pd_train_node" ]]; then
    echo "$name: target/$profile/pd_sim_node or pd_train_node is missing: run scripts/setup.sh"
    echo "$name: 0 passed, 1 failed"
    exit 1
  fi
  # shellcheck source=env.sh
  source "$here/scripts/env.sh"
  work="$(mktemp -d "/tmp/pro_dueling_$name.XXXXXX")"
  export ROS_HOME="$work/home" ROS_LOG_DIR="$work/log"
  mkdir -p "$ROS_HOME"
}
