#!/usr/bin/env bash
# Sets everything up (Debian packages, release build) and runs every test:
# the unit tests (cargo test, no ROS master needed), the rostest
# integration tests (each starts and stops its own master), the Python
# tests, the start-up test, the supervisor test and the catkin workspace
# test.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bash scripts/setup.sh || { echo "test: setup failed"; exit 1; }

# This run's logs, in a folder of its own (two runs never share one).
logs="$(mktemp -d /tmp/pro_dueling_test.XXXXXX)"
echo "test: logs in $logs"

echo "== cargo test (release) =="
cargo test --release 2>&1 | tee "$logs/cargo_test.log"
cargo_rc=${PIPESTATUS[0]}
cargo_passed=$(grep -Eo '[0-9]+ passed' "$logs/cargo_test.log" | awk '{s+=$1} END {print s+0}')
cargo_failed=$(grep -Eo '[0-9]+ failed' "$logs/cargo_test.log" | awk '{s+=$1} END {print s+0}')
if [[ $cargo_rc -ne 0 && $cargo_failed -eq 0 ]]; then cargo_failed=1; fi

# counts LOG PREFIX RC: the last "PREFIX: N passed, M failed" line of LOG
# into $passed and $failed. A non-zero RC with no failure counted, or no
# count at all, is one failure: never a silent pass.
counts() {
  local line
  line="$(grep -E "^$2: [0-9]+ passed, [0-9]+ failed$" "$1" | tail -1 || true)"
  passed="$(echo "$line" | sed -n 's/.*: \([0-9]*\) passed, .*/\1/p')"
  failed="$(echo "$line" | sed -n 's/.* passed, \([0-9]*\) failed$/\1/p')"
  passed=${passed:-0}; failed=${failed:-0}
  if [[ $3 -ne 0 && $failed -eq 0 ]] || [[ $passed -eq 0 && $failed -eq 0 ]]; then failed=1; fi
}

# Always run (through bash, so a lost execute bit does not matter); a
# missing script or one that prints no count is a failure, never a skip.
echo "== rostest =="
bash scripts/rostest.sh 2>&1 | tee "$logs/rostest.log"
counts "$logs/rostest.log" rostest "${PIPESTATUS[0]}"
ros_passed=$passed; ros_failed=$failed

# Python through scripts/env.sh, one test each: gazebo_msgs, the Python
# state and reward (python/pro_dueling/state.py) against the Rust ones
# (tests/fixtures/state_parity.json, checked by tests/state_parity.rs), and
# scripts/episode_ends.py on a made-up experiment, scripts/path_value.py and
# scripts/first_goals.py on made-up run directories.
echo "== python (scripts/env.sh) =="
py_passed=0; py_failed=0
for t in python_env state_parity episode_ends path_value first_goals; do
  if bash scripts/env.sh /usr/bin/python3 "tests/$t.py" 2>&1 | tee "$logs/$t.log"; then
    py_passed=$((py_passed + 1))
  else
    py_failed=$((py_failed + 1))
  fi
done

# The start-up test (20 starts of simulator + trainer; one test).
echo "== start-up =="
if bash tests/startup.sh 2>&1 | tee "$logs/startup.log" && grep -q "^startup: [0-9]* passed, 0 failed$" "$logs/startup.log"; then
  start_passed=1; start_failed=0
else
  start_passed=0; start_failed=1
fi

# The supervisor test (tests/supervisor.sh: SIGTERM, SIGINT, SIGHUP and
# SIGKILL to pd_sim_node --respawn-on-crash leave no simulator behind, and
# a train.launch stopped with SIGINT leaves no process; about 25 s),
# counted by its checks; no count is a failure.
echo "== supervisor =="
bash tests/supervisor.sh 2>&1 | tee "$logs/supervisor.log"
counts "$logs/supervisor.log" supervisor "${PIPESTATUS[0]}"
sup_passed=$passed; sup_failed=$failed

# The catkin workspace test (tests/catkin_workspace.sh: catkin_make, install,
# run_tests of three rostests, catkin build, catkin_lint; about 2 minutes
# with target/ current), counted by its checks; no count is a failure.
echo "== catkin workspace =="
bash tests/catkin_workspace.sh 2>&1 | tee "$logs/catkin_workspace.log"
counts "$logs/catkin_workspace.log" catkin_workspace "${PIPESTATUS[0]}"
catkin_passed=$passed; catkin_failed=$failed

total_passed=$((cargo_passed + ros_passed + py_passed + start_passed + sup_passed + catkin_passed))
total_failed=$((cargo_failed + ros_failed + py_failed + start_failed + sup_failed + catkin_failed))
echo "cargo: ${cargo_passed} passed, ${cargo_failed} failed; rostest: ${ros_passed} passed, ${ros_failed} failed; python: ${py_passed} passed, ${py_failed} failed; start-up: ${start_passed} passed, ${start_failed} failed; supervisor: ${sup_passed} passed, ${sup_failed} failed; catkin: ${catkin_passed} passed, ${catkin_failed} failed"
echo "tests: ${total_passed} passed, ${total_failed} failed"
[[ $total_failed -eq 0 && $total_passed -gt 0 ]]
