#!/usr/bin/env bash
# Off-screen picture of the running simulation:
#   bash scripts/snapshot.sh OUT.png [WORLD] [SECONDS]
# Starts a private X server (Xvfb) and a private ROS master, launches
# sim.launch with rviz in WORLD (default mixed1; a task name from
# config/tasks.yaml also places the robot at the task's start and draws its
# goal), drives the robot forward, turning right, for SECONDS (default 6) of
# simulated time so that the trajectory shows, grabs the screen with
# ImageMagick's `import -window root`, and stops everything it started.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:?usage: snapshot.sh OUT.png [WORLD] [SECONDS]}"
world="${2:-mixed1}"
drive="${3:-6}"
case "$out" in /*) ;; *) out="$PWD/$out" ;; esac

export ROS_PACKAGE_PATH="$here${ROS_PACKAGE_PATH:+:$ROS_PACKAGE_PATH}"
export ROS_HOSTNAME=localhost
export PRO_DUELING_PROFILE="${PRO_DUELING_PROFILE:-release}"
if [[ ! -x "$here/target/$PRO_DUELING_PROFILE/pd_sim_node" ]]; then
  echo "snapshot: target/$PRO_DUELING_PROFILE/pd_sim_node is missing: run scripts/setup.sh" >&2
  exit 1
fi

# Start pose and goal from the task list when WORLD names a task.
read -r x y yaw goal < <(/usr/bin/python3 - "$here/config/tasks.yaml" "$world" <<'EOF'
import sys, yaml
tasks = yaml.safe_load(open(sys.argv[1])).get("tasks", [])
t = next((t for t in tasks if t.get("name") == sys.argv[2]), None)
if t:
    sx, sy, syaw = t["start"]
    print(sx, sy, syaw, "[%s,%s]" % tuple(t["goal"]))
else:
    print(0, 0, 0, "-")
EOF
)
[[ "$goal" == "-" ]] && goal=""

# shellcheck source=lib.sh
source "$here/scripts/lib.sh"
port="$(pd_free_port)"
export ROS_MASTER_URI="http://localhost:$port"
work="$(mktemp -d /tmp/pro_dueling_snapshot.XXXXXX)"
export ROS_HOME="$work" ROS_LOG_DIR="$work/log"

display=""
for n in $(seq 90 120); do
  if [[ ! -e "/tmp/.X11-unix/X$n" && ! -e "/tmp/.X$n-lock" ]]; then display=":$n"; break; fi
done
[[ -n "$display" ]] || { echo "snapshot: no free X display" >&2; exit 1; }

pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
}
trap cleanup EXIT

Xvfb "$display" -screen 0 1200x846x24 +extension GLX -nolisten tcp >"$work/xvfb.log" 2>&1 &
pids+=($!)
export DISPLAY="$display"
# rviz needs OpenGL; Mesa's software renderer serves Xvfb.
export LIBGL_ALWAYS_SOFTWARE=1

# The picture shows the 3D view: the snapshot's copy of the configuration
# hides the side docks.
/usr/bin/python3 - "$here/rviz/pro_dueling.rviz" "$work/snapshot.rviz" <<'EOF'
import sys, yaml
cfg = yaml.safe_load(open(sys.argv[1]))
g = cfg["Window Geometry"]
g["Hide Left Dock"] = g["Hide Right Dock"] = True
for panel in ("Displays", "Selection", "Tool Properties", "Views"):
    g[panel] = {"collapsed": True}
yaml.safe_dump(cfg, open(sys.argv[2], "w"), default_flow_style=False, sort_keys=False)
EOF

roslaunch -p "$port" pro_dueling sim.launch world:="$world" rviz:=true mode:=realtime rviz_config:="$work/snapshot.rviz" \
  x:="$x" y:="$y" yaw:="$yaw" ${goal:+goal:="$goal"} >"$work/launch.log" 2>&1 &
pids+=($!)

# Wait for the simulator, then drive: forward with a gentle right turn (angular z < 0 turns clockwise).
has_scan() { [[ "$(rostopic list 2>/dev/null || true)" == *$'\n'/scan$'\n'* ]]; }
for _ in $(seq 1 120); do
  has_scan && break
  sleep 0.5
done
has_scan || { echo "snapshot: the simulator did not start; see $work/launch.log" >&2; tail -5 "$work/launch.log" >&2; exit 1; }
rostopic pub -r 10 /cmd_vel geometry_msgs/Twist '{linear: {x: 0.15}, angular: {z: -0.3}}' >/dev/null 2>&1 &
pids+=($!)
sleep "$drive"
kill "${pids[-1]}" 2>/dev/null || true
# The diff drive keeps the last command (as Gazebo's does): stop it.
rostopic pub -1 /cmd_vel geometry_msgs/Twist '{}' >/dev/null 2>&1 || true
# Let rviz draw the last markers (software GL is slow).
sleep 6
import -display "$display" -window root "$out"
echo "snapshot: wrote $out ($world, logs in $work)"
