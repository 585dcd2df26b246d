#!/usr/bin/env bash
# The main job: sets everything up (Debian packages, release build), then
# trains Pro-Dueling DQN in the paper's mixed obstacles world (1), headless,
# with the paper's protocol (500 episodes, config/agent.yaml), writes the run
# directory with its plots, and ends with the run's summary. Extra arguments
# go to roslaunch, e.g.
#   bash scripts/main.sh seed:=2 algorithm:=dqn
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$here/scripts/setup.sh"
source "$here/scripts/env.sh"
# The run directory train.launch will use, so that its summary can be
# printed at the end: run_dir:=, else runs/mixed1_ALGORITHM_seedSEED.
algorithm=pro_dueling seed=1 run_dir=""
for a in "$@"; do
  case "$a" in
    algorithm:=*) algorithm="${a#algorithm:=}" ;;
    seed:=*) seed="${a#seed:=}" ;;
    run_dir:=*) run_dir="${a#run_dir:=}" ;;
  esac
done
run_dir="${run_dir:-$here/runs/mixed1_${algorithm}_seed${seed}}"
# A private master on a free port, so a roscore the user already runs is
# left alone. It is started here rather than by roslaunch: a roslaunch that
# did not start the master ends by itself once its nodes have (the trainer
# with its summary, then the simulator), with no REQUIRED-process error.
# shellcheck source=lib.sh
source "$here/scripts/lib.sh"
port="$(pd_free_port)"
export ROS_MASTER_URI="http://localhost:${port}"
started="$(mktemp)"
roscore -p "$port" > "$started.roscore.log" 2>&1 &
core=$!
trap 'kill "$core" 2>/dev/null; wait "$core" 2>/dev/null; rm -f "$started" "$started.roscore.log"' EXIT
for _ in $(seq 100); do
  rosparam list > /dev/null 2>&1 && break
  kill -0 "$core" 2>/dev/null || { cat "$started.roscore.log" >&2; echo "main: roscore did not start" >&2; exit 1; }
  sleep 0.2
done
rc=0
roslaunch pro_dueling train_mixed.launch required:=false "$@" || rc=$?
echo
# roslaunch exits 0 whatever its nodes did: a summary written by this run
# is what says that training finished.
if [[ "$run_dir/summary.json" -nt "$started" ]]; then
  "$here/target/${PRO_DUELING_PROFILE:-release}/pd_report" brief "$run_dir"
else
  echo "main: no new summary in $run_dir (training did not finish; resume with: bash scripts/main.sh resume:=true $*)" >&2
  [[ $rc -ne 0 ]] || rc=1
fi
exit "$rc"
