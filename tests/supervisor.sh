#!/usr/bin/env bash
# Supervisor test: `pd_sim_node --respawn-on-crash` (what train.launch
# starts) passes SIGTERM, SIGINT and SIGHUP on to the simulator it runs,
# and nothing of a stopped run is left behind:
#
#  1-3. the supervisor alone (the arguments sim.launch gives, on a private
#       master): after SIGTERM, SIGINT or SIGHUP to the supervisor, the
#       supervisor and its simulator are gone within 5 s;
#  4.   SIGKILL to the supervisor (what roslaunch sends 17 s after a SIGINT
#       that did not end a node) takes the simulator with it within 5 s;
#  5.   `roslaunch pro_dueling train.launch` on a private master, stopped
#       with SIGINT once the first episode is in episodes.csv: within 15 s
#       no process of the run is left (no pd_sim_node, no pd_train_node, no
#       roslaunch);
#  6.   a 40-episode `train.launch` whose simulator is frozen (SIGSTOP)
#       for 5 s after the second episode and then let go (SIGCONT): the
#       trainer warns, subscribes to scan and odom again (or retries its
#       service call), the run finishes by itself within 60 s, and
#       episodes.csv holds episodes 0-39, each once;
#  7.   `train.launch sim:=false` against a simulator that serves the
#       services but does not subscribe to cmd_vel (remapped away) for 8 s,
#       then a normal one in its place: the trainer warns and advertises
#       cmd_vel again while nobody subscribes, and the 5-episode run then
#       finishes with episodes 0-4 once each.
#
# Processes are told apart by ROS_HOME in /proc/PID/environ: this run's
# own temporary folder, which every node of the run inherits.
#
#   bash tests/supervisor.sh
#
# Prints one line per check and ends with `supervisor: N passed, M failed`
# (counting checks); exits non-zero if any failed. About 60 s.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck source=../scripts/lib.sh
source "$here/scripts/lib.sh"
pd_ros_test_setup supervisor
sim="$here/target/$profile/pd_sim_node"

passed=0; failed=0
ok() { passed=$((passed + 1)); echo "supervisor: ok: $1"; }
fail() { failed=$((failed + 1)); echo "supervisor: FAILED: $1"; }

# Whether PID runs (a zombie does not: PID 1 may never reap it).
alive() { [[ -r /proc/$1/stat ]] && [[ "$(sed 's/.*) //' "/proc/$1/stat" 2>/dev/null | cut -c1)" != Z ]]; }
# The live processes of this run named NAME (by /proc/PID/comm).
ours() {
  local p comm
  for p in /proc/[0-9]*; do
    comm="$(cat "$p/comm" 2>/dev/null)" || continue
    [[ "$comm" == "$1" ]] || continue
    { tr '\0' '\n' < "$p/environ"; } 2>/dev/null | grep -qxF "ROS_HOME=$ROS_HOME" || continue
    alive "${p#/proc/}" && echo "${p#/proc/}"
  done
}
# Waits up to $1 s for `$2...` to succeed.
wait_for() {
  local deadline=$((SECONDS + $1)); shift
  until "$@"; do ((SECONDS < deadline)) || return 1; sleep 0.1; done
}
# Whether the master at $ROS_MASTER_URI has the service $1.
has_service() {
  /usr/bin/python3 - "$1" <<'EOF' 2>/dev/null
import os, sys, xmlrpc.client
code, _, _ = xmlrpc.client.ServerProxy(os.environ["ROS_MASTER_URI"]).lookupService("/supervisor_test", sys.argv[1])
sys.exit(0 if code == 1 else 1)
EOF
}
none_left() { [[ -z "$(ours "$1")" ]]; }
# Starts a private roscore (log $work/$1), sets port, ROS_MASTER_URI and core;
# fails (counted) unless the master answers within 20 s.
start_master() {
  port="$(pd_free_port)"
  export ROS_MASTER_URI="http://localhost:$port"
  roscore -p "$port" >"$work/$1" 2>&1 &
  core=$!
  wait_for 20 /usr/bin/python3 -c 'import os, xmlrpc.client; xmlrpc.client.ServerProxy(os.environ["ROS_MASTER_URI"]).getPid("/t")' 2>/dev/null && return 0
  fail "no ROS master on port $port within 20 s (log $work/$1)"
  return 1
}
# Starts `train.launch` in the discrete world for $2 episodes on a private
# master, run folder $work/$1, output in $work/$1.log; sets run, log, launch.
start_training() {
  port="$(pd_free_port)"
  export ROS_MASTER_URI="http://localhost:$port"
  run="$work/$1"
  log="$work/$1.log"
  roslaunch -p "$port" pro_dueling train.launch task:=discrete episodes:="$2" seed:=1 run_dir:="$run" >"$log" 2>&1 &
  launch=$!
}
# Whether the run's episodes.csv has at least $1 episodes.
episodes_at_least() { [[ -f "$run/episodes.csv" ]] && (($(wc -l < "$run/episodes.csv") > $1)); }
# Leaves nothing of the run behind, whatever happened. A roslaunch killed
# outright leaves its master and rosout running.
clean_up_training() {
  for p in $(ours pd_sim_node) $(ours pd_train_node); do kill -CONT "$p" 2>/dev/null; kill -KILL "$p" 2>/dev/null; done
  kill -KILL "$launch" 2>/dev/null; wait "$launch" 2>/dev/null
  for p in $(ours rosmaster) $(ours rosout); do kill -TERM "$p" 2>/dev/null; done
}

# --- 1-4: the supervisor alone ----------------------------------------------
start_master roscore.log
for sig in TERM INT HUP KILL; do
  log="$work/sim_$sig.log"
  # As sim.launch starts it (respawn_on_crash:=true), parameters as
  # arguments; a namespace per signal, so that a registration left by the
  # one before cannot pass for this one's.
  "$sim" --respawn-on-crash __name:=sim_node __ns:="/sig_$sig" _mode:=lockstep _world:=empty \
    _robot:="$here/urdf/pro_dueling_burger.urdf" _package_root:="$here" >"$log" 2>&1 &
  sup=$!
  child=""
  if wait_for 20 has_service "/sig_$sig/gazebo/set_model_state"; then
    child="$(pgrep -P "$sup" | head -1)"
  fi
  if [[ -z "$child" ]]; then
    fail "SIG$sig: the supervised simulator did not come up within 20 s (log $log)"
    kill -KILL "$sup" 2>/dev/null; wait "$sup" 2>/dev/null
    continue
  fi
  kill -"$sig" "$sup"
  if [[ $sig == KILL ]]; then
    # Nothing can be forwarded: the simulator must notice by itself.
    wait "$sup" 2>/dev/null
    if wait_for 5 none_left pd_sim_node; then
      ok "SIGKILL to the supervisor: the simulator (pid $child) went with it"
    else
      fail "SIGKILL to the supervisor: the simulator (pid $child) is still running 5 s later"
      kill -KILL "$child" 2>/dev/null
    fi
    continue
  fi
  if wait_for 5 eval '! alive '"$sup"; then
    wait "$sup"; rc=$?
    if wait_for 2 none_left pd_sim_node; then
      ok "SIG$sig to the supervisor: it exited (status $rc) and its simulator (pid $child) is gone"
    else
      fail "SIG$sig to the supervisor: it exited (status $rc) but the simulator (pid $child) still runs"
      kill -KILL "$child" 2>/dev/null
    fi
  else
    fail "SIG$sig to the supervisor: still running 5 s later (simulator pid $child alive: $(alive "$child" && echo yes || echo no))"
    kill -KILL "$sup" "$child" 2>/dev/null; wait "$sup" 2>/dev/null
  fi
done
kill -INT "$core" 2>/dev/null; wait "$core" 2>/dev/null

# --- 5: a training launch stopped with SIGINT --------------------------------
start_training run 50
if wait_for 40 episodes_at_least 1; then
  kill -INT "$launch"
  t0=$SECONDS
  if wait_for 15 eval 'none_left pd_sim_node && none_left pd_train_node && ! alive '"$launch"; then
    ok "train.launch stopped with SIGINT after its first episode: no process of the run left after $((SECONDS - t0)) s"
  else
    fail "train.launch stopped with SIGINT: 15 s later still running: sim_node [$(ours pd_sim_node | tr '\n' ' ')] train_node [$(ours pd_train_node | tr '\n' ' ')] roslaunch [$(alive "$launch" && echo "$launch")] (log $log)"
  fi
else
  fail "train.launch: no first episode within 40 s (log $log)"
fi
clean_up_training

# --- 6: a frozen simulator ---------------------------------------------------
start_training run_frozen 40
if wait_for 40 episodes_at_least 2; then
  # The simulator itself, not its supervisor (which would only forward it).
  frozen=""
  for p in $(ours pd_sim_node); do pgrep -P "$p" >/dev/null || frozen="$p"; done
  if [[ -z "$frozen" ]] || ! kill -STOP "$frozen"; then
    fail "train.launch (frozen simulator): no simulator process to freeze (finished already? $(episodes_at_least 39 && echo "all 40 episodes are in") log $log)"
  else
  sleep 5
  kill -CONT "$frozen"
  if wait_for 60 eval '! alive '"$launch"; then
    got="$(tail -n +2 "$run/episodes.csv" | cut -d, -f1 | tr '\n' ' ')"
    if [[ "$got" == "$(seq -s ' ' 0 39) " ]]; then
      ok "simulator frozen for 5 s (pid $frozen): the run finished with episodes 0-39 once each ($(grep -c 'subscribing to them again' "$log") re-subscriptions, $(grep -c 'WARN.*service ' "$log") service warnings)"
    else
      fail "simulator frozen for 5 s: episodes.csv holds episodes [$got], not 0-39 once each (log $log)"
    fi
  else
    fail "simulator frozen for 5 s: the run had not finished 60 s after SIGCONT (log $log)"
  fi
  fi
else
  fail "train.launch (frozen simulator): no second episode within 40 s (log $log)"
fi
clean_up_training

# --- 7: a simulator that does not subscribe to cmd_vel -------------------------
sim_args=(__name:=sim_node _mode:=lockstep _world:=discrete _robot:="$here/urdf/pro_dueling_burger.urdf" _package_root:="$here")
if start_master roscore7.log; then
  "$sim" "${sim_args[@]}" cmd_vel:=nowhere >"$work/sim_deaf.log" 2>&1 &
  deaf=$!
  run="$work/run_deaf"
  log="$work/run_deaf.log"
  wait_for 20 has_service /gazebo/set_model_state
  roslaunch -p "$port" pro_dueling train.launch sim:=false task:=discrete episodes:=5 seed:=1 run_dir:="$run" >"$log" 2>&1 &
  launch=$!
  sleep 8
  kill -INT "$deaf"; wait "$deaf" 2>/dev/null
  "$sim" "${sim_args[@]}" >"$work/sim_hearing.log" 2>&1 &
  if wait_for 60 eval '! alive '"$launch"; then
    got="$(tail -n +2 "$run/episodes.csv" 2>/dev/null | cut -d, -f1 | tr '\n' ' ')"
    again="$(grep -c 'advertising it again' "$log")"
    if [[ "$got" == "0 1 2 3 4 " && $again -ge 1 ]]; then
      ok "a simulator deaf to cmd_vel for 8 s, then a normal one: $again warnings with cmd_vel advertised again, then episodes 0-4 once each"
    else
      fail "a simulator deaf to cmd_vel: episodes [$got] (want 0-4), $again warnings advertising cmd_vel again (want >= 1) (log $log)"
    fi
  else
    fail "a simulator deaf to cmd_vel, then a normal one: the run had not finished 60 s later (log $log)"
  fi
fi
clean_up_training
kill -INT "$core" 2>/dev/null; wait "$core" 2>/dev/null

echo "supervisor: logs in $work"
echo "supervisor: $passed passed, $failed failed"
((failed == 0))
