#!/usr/bin/env bash
# Catkin workspace test (issue 11): builds fresh catkin workspaces in a
# temporary folder, with this checkout symlinked into src/ and cargo's target
# folder shared with the checkout (-DPRO_DUELING_CARGO_TARGET_DIR), so a
# build takes seconds when target/release is current (scripts/setup.sh).
# Checks, each counted:
#   - catkin_make: the nodes in devel/lib/pro_dueling/, roslaunch resolves
#     sim_node and train_node there, `import gazebo_msgs.srv` (and
#     pro_dueling.state) from the devel space, a 2-episode
#     train_mixed.launch from the devel space;
#   - catkin_make install: lib/pro_dueling/ and share/pro_dueling/ laid
#     out, the same checks from the install space (only install/setup.bash
#     sourced), pd_train_sim with no ROS environment at all;
#   - catkin_make run_tests: the rostests given (default: the three that
#     came after the catkin support, gym, persistent_service and
#     moving_obstacles; `--rostests all` runs every tests/*.test: 231 s here for
#     the 15, against 51 s for the three), judged by catkin_test_results and one result file each;
#   - catkin build (catkin-tools) in a second workspace: the nodes in its
#     devel space, roslaunch resolves them there, a 2-episode launch;
#   - catkin_lint -W2: no errors and no warnings.
#
#   bash tests/catkin_workspace.sh [--rostests all|none|NAME[,NAME...]] [--no-catkin-tools] [--keep]
#
# Prints one line per check and ends with `catkin_workspace: N passed, M
# failed`; exits non-zero if any failed. The workspaces are removed unless
# --keep is given or a check failed (their path is printed). Needs Debian's
# catkin, librostest-dev, catkin-tools and catkin-lint (scripts/setup.sh)
# and a release build in target/ (without one, the first catkin build runs
# the whole cargo build: 20+ minutes on 2 cores).
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck source=../scripts/lib.sh
source "$here/scripts/lib.sh"

rostests="gym,persistent_service,moving_obstacles"
catkin_tools=1
keep=0
while (($#)); do
  case "$1" in
    --rostests) rostests="$2"; shift 2 ;;
    --rostests=*) rostests="${1#*=}"; shift ;;
    --no-catkin-tools) catkin_tools=0; shift ;;
    --keep) keep=1; shift ;;
    *) echo "usage: bash tests/catkin_workspace.sh [--rostests all|none|NAME[,NAME...]] [--no-catkin-tools] [--keep]"; exit 2 ;;
  esac
done
if [[ "$rostests" == all ]]; then
  rostests=""
  for f in "$here"/tests/*.test; do rostests+="${rostests:+,}$(basename "$f" .test)"; done
elif [[ "$rostests" == none ]]; then
  rostests=""
fi

passed=0; failed=0; failures=()
ok() { passed=$((passed + 1)); echo "catkin_workspace: ok: $1"; }
fail() {
  failed=$((failed + 1)); failures+=("$1")
  echo "catkin_workspace: FAILED: $1${2:+; log $2:}"
  [[ -n "${2:-}" && -f "$2" ]] && grep -E "rror|FAIL|Traceback|CMake Warning|WARN" "$2" | head -20
  return 0
}
check() { local what="$1"; shift; if "$@"; then ok "$what"; else fail "$what"; fi; }
finish() {
  echo "catkin_workspace: logs in $logs"
  ((failed)) && printf 'catkin_workspace: failed: %s\n' "${failures[@]}"
  echo "catkin_workspace: $passed passed, $failed failed"
  ((failed == 0))
  exit
}

for tool in catkin_make catkin_lint catkin_test_results roslaunch; do
  command -v "$tool" >/dev/null || { fail "$tool is missing (bash scripts/setup.sh installs it)"; }
done
[[ -n "$(find /usr/lib /usr/share -path "*/cmake/rostest/rostestConfig.cmake" -print -quit 2>/dev/null)" ]] \
  || fail "rostest's CMake config is missing (Debian's librostest-dev; bash scripts/setup.sh installs it)"
if ((catkin_tools)) && ! command -v catkin >/dev/null; then
  fail "catkin (catkin-tools) is missing (bash scripts/setup.sh installs it; --no-catkin-tools skips it)"
fi
for b in pd_sim_node pd_train_node pd_navigate_node pd_report pd_train_sim; do
  [[ -x "$here/target/release/$b" ]] || fail "target/release/$b is missing: run scripts/setup.sh first (a catkin build would otherwise start the whole cargo build)"
done
logs="$(mktemp -d /tmp/pro_dueling_catkin.XXXXXX)"
((failed)) && finish

# A clean ROS environment: nothing of a sourced workspace or of
# scripts/env.sh leaks into the workspaces (each step sources its own
# setup.bash in a subshell).
unset ROS_PACKAGE_PATH ROS_MASTER_URI CMAKE_PREFIX_PATH PYTHONPATH ROS_DISTRO ROS_ETC_DIR ROS_ROOT PKG_CONFIG_PATH LD_LIBRARY_PATH
unset PRO_DUELING_ROOT PRO_DUELING_PROFILE GAZEBO_MODEL_PATH
export ROS_HOSTNAME=localhost ROS_HOME="$logs/ros_home" ROS_LOG_DIR="$logs/ros_log"
mkdir -p "$ROS_HOME"
cmake_args=(-DPYTHON_EXECUTABLE=/usr/bin/python3 "-DPRO_DUELING_CARGO_TARGET_DIR=$here/target")
nodes=(sim_node train_node navigate_node report_node pd_train_sim)
launch_pids=()
cleanup() {
  local p
  for p in "${launch_pids[@]}"; do kill -INT "$p" 2>/dev/null; done
}
trap cleanup EXIT

# In a subshell with SETUP (a setup.bash) sourced: the rest of the arguments.
# (setup.bash reads unset variables: no `set -u` while it runs.)
in_space() { local setup="$1"; shift; ( set +u; source "$setup" || exit 1; set -u; "$@" ); }

# The path roslaunch would exec for NODE (a node name in train_mixed.launch).
node_path() { roslaunch --args "/$1" pro_dueling train_mixed.launch 2>/dev/null | awk '{print $1}'; }

resolves_in() { # DIR: roslaunch runs sim_node and train_node from DIR
  local dir="$1" n p
  for n in sim_node train_node; do
    p="$(node_path "$n")"
    if [[ "$p" != "$dir/$n" ]]; then echo "  roslaunch runs /$n as '$p', not $dir/$n"; return 1; fi
  done
}

executables_in() { # DIR: the five node executables are there
  local dir="$1" n
  for n in "${nodes[@]}"; do
    [[ -x "$dir/$n" && ! -d "$dir/$n" ]] || { echo "  $dir/$n is missing"; return 1; }
  done
}

python_from() { # PREFIX: gazebo_msgs.srv and pro_dueling.state import from PREFIX
  local prefix="$1" out
  out="$(/usr/bin/python3 -c '
import gazebo_msgs, gazebo_msgs.msg, gazebo_msgs.srv, pro_dueling, pro_dueling.state
from gazebo_msgs.srv import SetModelState, SpawnModel, GetModelState, DeleteModel
from gazebo_msgs.msg import ModelState
print(gazebo_msgs.__file__)
print(pro_dueling.__file__)' 2>&1)" || { echo "$out" | sed 's/^/  /'; return 1; }
  while read -r f; do
    [[ "$f" == "$prefix"/* ]] || { echo "  imported $f, not from $prefix"; return 1; }
  done <<<"$out"
}

launch_two_episodes() { # NAME: a 2-episode train_mixed.launch on a private master
  local name="$1" run="$logs/run_$1" log="$logs/launch_$1.log" port pid start=$SECONDS rows
  port="$(pd_free_port)"
  ROS_MASTER_URI="http://localhost:$port" timeout 600 roslaunch -p "$port" pro_dueling train_mixed.launch \
    episodes:=2 run_dir:="$run" >"$log" 2>&1 &
  pid=$!; launch_pids+=("$pid")
  wait "$pid"
  rows=0; [[ -f "$run/episodes.csv" ]] && rows=$(($(wc -l <"$run/episodes.csv") - 1))
  if ((rows == 2)) && [[ -f "$run/summary.json" ]]; then
    echo "  $name: 2 episodes and summary.json in $((SECONDS - start)) s"
  else
    echo "  $name: $rows episodes, summary.json $([[ -f "$run/summary.json" ]] && echo present || echo missing) after $((SECONDS - start)) s; log $log:"
    grep -E "ERROR|rror|REQUIRED|died" "$log" | head -10 | sed 's/^/    /'
    return 1
  fi
}

# --- catkin_make: devel space ---------------------------------------------
ws="$logs/ws"
mkdir -p "$ws/src"
ln -s "$here" "$ws/src/pro_dueling"
start=$SECONDS
if catkin_make -C "$ws" "${cmake_args[@]}" >"$logs/catkin_make.log" 2>&1; then
  ok "catkin_make ($((SECONDS - start)) s)"
else
  fail "catkin_make" "$logs/catkin_make.log"; finish
fi
devel="$ws/devel"
check "devel space: nodes in devel/lib/pro_dueling" executables_in "$devel/lib/pro_dueling"
check "devel space: roslaunch runs the nodes from devel/lib/pro_dueling" in_space "$devel/setup.bash" resolves_in "$devel/lib/pro_dueling"
check "devel space: import gazebo_msgs.srv, pro_dueling.state" in_space "$devel/setup.bash" python_from "$devel"
check "devel space: train_mixed.launch episodes:=2" in_space "$devel/setup.bash" launch_two_episodes devel

# --- catkin_make install ----------------------------------------------------
start=$SECONDS
if catkin_make -C "$ws" install >"$logs/catkin_make_install.log" 2>&1; then
  ok "catkin_make install ($((SECONDS - start)) s)"
else
  fail "catkin_make install" "$logs/catkin_make_install.log"; finish
fi
inst="$ws/install"
install_layout() {
  local d
  executables_in "$inst/lib/pro_dueling" || return 1
  for d in package.xml launch/train_mixed.launch config/agent.yaml config/tasks.yaml urdf worlds/mixed1.world models rviz msg_defs/gazebo_msgs; do
    [[ -e "$inst/share/pro_dueling/$d" ]] || { echo "  share/pro_dueling/$d is missing"; return 1; }
  done
  for d in gazebo_msgs/srv pro_dueling/state.py; do
    [[ -e "$inst/lib/python3/dist-packages/$d" ]] || { echo "  lib/python3/dist-packages/$d is missing"; return 1; }
  done
}
check "install space: lib/pro_dueling, share/pro_dueling, Python packages" install_layout
rospack_finds_install() {
  local p; p="$(rospack find pro_dueling)"
  [[ "$p" == "$inst/share/pro_dueling" ]] || { echo "  rospack find pro_dueling: $p"; return 1; }
}
check "install space: rospack find pro_dueling is share/pro_dueling" in_space "$inst/setup.bash" rospack_finds_install
check "install space: roslaunch runs the nodes from lib/pro_dueling" in_space "$inst/setup.bash" resolves_in "$inst/lib/pro_dueling"
check "install space: import gazebo_msgs.srv, pro_dueling.state" in_space "$inst/setup.bash" python_from "$inst"
check "install space: train_mixed.launch episodes:=2" in_space "$inst/setup.bash" launch_two_episodes install
# pd_train_sim (no ROS) finds share/pro_dueling beside itself: from / and
# with nothing of ROS or the checkout in the environment.
train_sim_bare() {
  local run="$logs/run_train_sim" log="$logs/train_sim.log"
  (cd / && env -i HOME="$HOME" PATH=/usr/bin:/bin timeout 300 "$inst/lib/pro_dueling/pd_train_sim" train \
    --task discrete --episodes 1 --out "$run" >"$log" 2>&1) \
    && [[ -f "$run/episodes.csv" ]] || { echo "  log $log:"; tail -5 "$log" | sed 's/^/    /'; return 1; }
}
check "install space: pd_train_sim with no ROS environment" train_sim_bare

# --- catkin_make run_tests ----------------------------------------------------
if [[ -n "$rostests" ]]; then
  IFS=, read -r -a rt <<<"$rostests"
  targets=()
  for t in "${rt[@]}"; do targets+=("run_tests_pro_dueling_rostest_tests_$t.test"); done
  results="$ws/build/test_results/pro_dueling"
  start=$SECONDS
  # From the sourced devel space, as a user runs it; run_tests exits 0 even
  # when tests fail: catkin_test_results and the result files judge.
  in_space "$devel/setup.bash" catkin_make -C "$ws" -j1 "${targets[@]}" >"$logs/run_tests.log" 2>&1
  rc=$?
  missing=()
  for t in "${rt[@]}"; do [[ -f "$results/rostest-tests_$t.xml" ]] || missing+=("$t"); done
  if ((rc == 0)) && ((${#missing[@]} == 0)) && catkin_test_results "$results" >"$logs/test_results.log" 2>&1; then
    ok "catkin_make run_tests: ${#rt[@]} rostests (${rostests}) in $((SECONDS - start)) s: $(tail -1 "$logs/test_results.log")"
  else
    catkin_test_results --verbose "$results" >"$logs/test_results.log" 2>&1
    fail "catkin_make run_tests (${rostests}; exit $rc${missing:+, no result for ${missing[*]}}) in $((SECONDS - start)) s" "$logs/test_results.log"
  fi
fi

# --- catkin build (catkin-tools) ----------------------------------------------
if ((catkin_tools)); then
  ws2="$logs/ws_tools"
  mkdir -p "$ws2/src"
  ln -s "$here" "$ws2/src/pro_dueling"
  start=$SECONDS
  if (cd "$ws2" && catkin init && catkin config --cmake-args "${cmake_args[@]}" && catkin build --no-status --no-notify) \
      >"$logs/catkin_build.log" 2>&1; then
    ok "catkin build ($((SECONDS - start)) s)"
    devel2="$ws2/devel"
    check "catkin build: nodes in devel/lib/pro_dueling" executables_in "$devel2/lib/pro_dueling"
    check "catkin build: roslaunch runs the nodes from devel/lib/pro_dueling" in_space "$devel2/setup.bash" resolves_in "$devel2/lib/pro_dueling"
    check "catkin build: import gazebo_msgs.srv, pro_dueling.state" in_space "$devel2/setup.bash" python_from "$devel2"
    check "catkin build: train_mixed.launch episodes:=2" in_space "$devel2/setup.bash" launch_two_episodes catkin_build
  else
    fail "catkin build" "$logs/catkin_build.log"
  fi
fi

# --- catkin_lint -----------------------------------------------------------------
# On the workspace's symlink, so the folder is named after the package.
if catkin_lint -W2 "$ws/src/pro_dueling" >"$logs/catkin_lint.log" 2>&1 && ! grep -Eq ": (error|warning):" "$logs/catkin_lint.log"; then
  ok "catkin_lint -W2: no errors or warnings ($(grep -c ': notice:' "$logs/catkin_lint.log") notices)"
else
  fail "catkin_lint -W2" "$logs/catkin_lint.log"
  sed 's/^/  /' "$logs/catkin_lint.log" | head -20
fi

if ((failed == 0 && keep == 0)); then
  rm -rf "$ws" "${ws2:-}"
else
  echo "catkin_workspace: workspaces kept in $logs"
fi
finish
