#!/usr/bin/env bash
# The main job: sets everything up (Debian packages, release build), then
# trains Pro-Dueling DQN in the paper's mixed obstacles world (1), headless,
# with the paper's settings (500 episodes, Table II), and writes the run
# directory with its plots. Extra arguments go to roslaunch, e.g.
#   bash scripts/main.sh seed:=2 algorithm:=dqn
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$here/scripts/setup.sh"
source "$here/scripts/env.sh"
# A private master on a free port, so a roscore the user already runs is
# left alone; roslaunch starts it and stops it at the end.
port="$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')"
export ROS_MASTER_URI="http://localhost:${port}"
exec roslaunch -p "$port" pro_dueling train_mixed.launch "$@"
