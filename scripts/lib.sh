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
