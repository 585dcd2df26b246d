#!/usr/bin/env bash
# Runs every tests/*.test with rostest and prints a closing
# `rostest: N passed, M failed` line (N and M count .test files); exits
# non-zero if any failed.
#
# Ports: Debian's rostest (1.15) starts its own rosmaster on port 0, i.e. a
# free port the kernel picks, and hands that URI to every node it launches;
# it never touches 11311 unless given --reuse-master (which we do not pass).
# So a user's roscore and two concurrent runs of this script cannot clash.
# Results and logs go to a fresh temporary folder per run for the same
# reason. Test files are given by path: rostest refuses a bare name that
# the package walk finds more than once.
#
# Binaries: the nodes are target/${PRO_DUELING_PROFILE:-release}/pd_*
# (see nodes/cargo_node.sh); build them first (scripts/setup.sh).
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
profile="${PRO_DUELING_PROFILE:-release}"
export PRO_DUELING_PROFILE="$profile"
if [[ ! -x "target/$profile/pd_sim_node" ]]; then
  echo "rostest: target/$profile/pd_sim_node is missing: run scripts/setup.sh"
  echo "rostest: 0 passed, 1 failed"
  exit 1
fi
# Set only here, after any cargo build: rosrust_msg's build script rescans
# ROS_PACKAGE_PATH when it changes.
export ROS_PACKAGE_PATH="$here${ROS_PACKAGE_PATH:+:$ROS_PACKAGE_PATH}"
export ROS_HOSTNAME="${ROS_HOSTNAME:-localhost}"
export GAZEBO_MODEL_PATH="${GAZEBO_MODEL_PATH:-}${GAZEBO_MODEL_PATH:+:}$here/models"
work="$(mktemp -d /tmp/pro_dueling_rostest.XXXXXX)"
export ROS_HOME="$work/home" ROS_LOG_DIR="$work/log" ROS_TEST_RESULTS_DIR="$work/results"
mkdir -p "$ROS_HOME"

tests=("$@")
if ((${#tests[@]} == 0)); then
  for f in tests/*.test; do tests+=("$(basename "$f")"); done
fi
passed=0; failed=0; failures=()
for t in "${tests[@]}"; do
  name="$(basename "$t" .test)"
  log="$work/$name.log"
  start=$SECONDS
  if timeout 900 rostest --text "$here/tests/$name.test" >"$log" 2>&1 && grep -q "^SUMMARY" "$log" && grep -q "\* RESULT: SUCCESS" "$log"; then
    passed=$((passed + 1))
    # Checks that do not apply to this launch skip visibly (unittest's
    # "OK (skipped=N)"), never pass silently.
    skipped="$(sed -n 's/.*OK (skipped=\([0-9]*\)).*/\1/p' "$log" | tail -1)"
    echo "rostest: $name ok ($((SECONDS - start)) s)${skipped:+, $skipped skipped (see the log)}"
  else
    failed=$((failed + 1)); failures+=("$name")
    echo "rostest: $name FAILED ($((SECONDS - start)) s), log $log:"
    grep -E "FAIL|ERROR|Error|Traceback|assert|sim_node:" "$log" | grep -v "^\[ROSUNIT\]" | head -40
  fi
done
echo "rostest: logs in $work"
((failed)) && echo "rostest: failed: ${failures[*]}"
echo "rostest: $passed passed, $failed failed"
((failed == 0))
