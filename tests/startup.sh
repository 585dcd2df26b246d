#!/usr/bin/env bash
# Start-up test: starts the simulator and the trainer together
# (`train.launch`, lockstep, each time on a private master) N times (default
# 20) and requires the first training episode in episodes.csv within
# LIMIT seconds of the launch (default 15 s; a start usually takes 2-5 s on
# a loaded 2-core machine, the first episode included). An earlier version of
# the nodes sometimes made no first episode for 36-40 s; this catches that.
#
#   bash tests/startup.sh [STARTS] [LIMIT_S]
#
# Prints one line per start and ends with `startup: N passed, M failed`
# (counting starts); exits non-zero if any start was late or failed.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
starts="${1:-20}"
limit="${2:-15}"
# shellcheck source=../scripts/lib.sh
source "$here/scripts/lib.sh"
pd_ros_test_setup startup

rows() { [[ -f "$1" ]] && echo $(($(wc -l < "$1") - 1)) || echo 0; }
# A failed start: count it and show its warnings.
late() {
  failed=$((failed + 1))
  echo "startup: start $1: $2; log $3:"
  grep -E "WARN|ERROR|error|waited|answered|subscribes" "$3" | head -10
}

passed=0; failed=0; times=()
for i in $(seq 1 "$starts"); do
  port="$(pd_free_port)"
  run="$work/run$i"
  log="$work/start$i.log"
  t0=$(date +%s%N)
  ROS_MASTER_URI="http://localhost:$port" roslaunch -p "$port" pro_dueling train.launch \
    task:=discrete episodes:=1 seed:="$i" run_dir:="$run" >"$log" 2>&1 &
  pid=$!
  first=""
  while kill -0 "$pid" 2>/dev/null; do
    if (($(rows "$run/episodes.csv") >= 1)); then first=$(date +%s%N); break; fi
    if (($(date +%s%N) - t0 > (limit + 5) * 1000000000)); then break; fi
    sleep 0.05
  done
  [[ -z "$first" && $(rows "$run/episodes.csv") -ge 1 ]] && first=$(date +%s%N)
  # Let the run finish (the greedy run, plots, summary), or stop it.
  for _ in $(seq 1 600); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  kill -INT "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
  if [[ -z "$first" ]]; then
    late "$i" "no first episode within $((limit + 5)) s" "$log"
    continue
  fi
  ms=$(((first - t0) / 1000000))
  times+=("$ms")
  if ((ms > limit * 1000)); then
    late "$i" "first episode after $ms ms (limit $limit s)" "$log"
  else
    passed=$((passed + 1))
    echo "startup: start $i: first episode after $ms ms"
  fi
done
if ((${#times[@]})); then
  sorted="$(printf '%s\n' "${times[@]}" | sort -n | tr '\n' ' ')"
  echo "startup: first episode after (ms, sorted): $sorted"
fi
echo "startup: logs in $work"
echo "startup: $passed passed, $failed failed"
((failed == 0))
