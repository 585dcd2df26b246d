#!/usr/bin/env bash
# The paper's comparison, made repeatable: trains every algorithm on every
# paper world with several seeds, then writes the comparison figures and
# tables. Each run is exactly the run `roslaunch pro_dueling train.launch`
# makes with the same seed in lockstep mode (the train rostest checks that
# pd_train_sim and train_node give the same episodes); --ros runs them over
# ROS instead, one after the other.
#
#   bash scripts/experiment.sh [--out DIR] [--seeds "1 2 3 4 5 6 7 8 9 10" (the default)] [--worlds "discrete u_shape mixed1 mixed2"]
#                              [--algorithms "pro_dueling dqn"] [--jobs N] [--ros] [--episodes N] [--config FILE]
#                              [--reward paper|sparse (default: each algorithm's own, as in the paper)]
#                              [--sim-seed-offset K (the simulator's seed, i.e. the laser noise, is S + K
#                               instead of S; another noise draw for the same learner seeds; not with --ros)]
#                              [--episode-ends (each run also writes DIR/WORLD/ALGORITHM_seedS.ends.csv, where
#                               each training episode ended: pd_train_sim train --episode-ends; not with --ros;
#                               python3 scripts/episode_ends.py DIR sums them up)]
#
# Output: DIR/WORLD/ALGORITHM_seedS/ (run directories), DIR/compare/
# (each world's figures, steps.png over all worlds, table.md), DIR/results.md
# (all worlds). Runs that already have a summary.json are kept, so an
# interrupted experiment continues where it stopped (a half-finished run is
# started again).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$here/runs/experiment"
seeds="1 2 3 4 5 6 7 8 9 10"
worlds="discrete u_shape mixed1 mixed2"
algorithms="pro_dueling dqn"
jobs=1
ros=false
episodes=""
config=""
reward=""
sim_offset=""
ends=""
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --seeds) seeds="$2"; shift 2 ;;
    --worlds) worlds="$2"; shift 2 ;;
    --algorithms) algorithms="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --episodes) episodes="$2"; shift 2 ;;
    --config) config="$(realpath "$2")"; shift 2 ;;
    --reward) reward="$2"; shift 2 ;;
    --sim-seed-offset) sim_offset="$2"; shift 2 ;;
    --episode-ends) ends=1; shift ;;
    --ros) ros=true; shift ;;
    -h|--help) sed -n 2,22p "$0"; exit 0 ;;
    *) echo "experiment.sh: unknown argument '$1' (try --help)" >&2; exit 2 ;;
  esac
done
if [ -n "$sim_offset" ]; then
  [[ "$sim_offset" =~ ^[0-9]+$ ]] || { echo "experiment.sh: --sim-seed-offset '$sim_offset' is not a whole number >= 0" >&2; exit 2; }
  if $ros; then echo "experiment.sh: --sim-seed-offset is for pd_train_sim runs, not --ros (train.launch seeds both from seed:=)" >&2; exit 2; fi
fi
if [ -n "$ends" ] && $ros; then echo "experiment.sh: --episode-ends is for pd_train_sim runs, not --ros" >&2; exit 2; fi
profile="${PRO_DUELING_PROFILE:-release}"
bin="$here/target/$profile"
for b in pd_train_sim pd_report; do
  [ -x "$bin/$b" ] || { echo "experiment.sh: $bin/$b is missing; run bash scripts/setup.sh first" >&2; exit 1; }
done
mkdir -p "$out"

# One line per run: world algorithm seed.
plan="$(for w in $worlds; do for a in $algorithms; do for s in $seeds; do echo "$w $a $s"; done; done; done)"

run_one() {
  local w="$1" a="$2" s="$3" dir="$out/$1/$2_seed$3"
  if [ -f "$dir/summary.json" ]; then echo "experiment: $w $a seed $s: done before, kept"; return 0; fi
  rm -rf "$dir"
  mkdir -p "$(dirname "$dir")"
  local t0=$SECONDS
  if $ros; then
    source "$here/scripts/env.sh"
    source "$here/scripts/lib.sh"
    local port
    port="$(pd_free_port)"
    # Spawn at the task's start, as train_WORLD.launch does.
    local start
    start="$(/usr/bin/python3 -c 'import sys, yaml
t = [t for t in yaml.safe_load(open(sys.argv[1]))["tasks"] if t["name"] == sys.argv[2]][0]
print("x:=%s y:=%s yaw:=%s" % tuple(t["start"][:3]))' "$here/config/tasks.yaml" "$w")"
    # shellcheck disable=SC2086
    ROS_MASTER_URI="http://localhost:$port" roslaunch -p "$port" pro_dueling train.launch task:="$w" $start \
      algorithm:="$a" seed:="$s" run_dir:="$dir" ${episodes:+episodes:=$episodes} ${config:+config:=$config} ${reward:+reward:=$reward} \
      > "$dir.log" 2>&1
  else
    # No checkpoints: a half-finished run starts again (a resumed run would
    # draw other laser noise than an uninterrupted one), and they cost time.
    "$bin/pd_train_sim" train --out "$dir" --task "$w" --algorithm "$a" --seed "$s" --checkpoints false \
      ${episodes:+--episodes $episodes} ${config:+--config $config} ${reward:+--reward $reward} \
      ${sim_offset:+--sim-seed $((s + sim_offset))} ${ends:+--episode-ends "$dir.ends.csv"} > "$dir.log" 2>&1
  fi
  [ -f "$dir/summary.json" ] || { echo "experiment: $w $a seed $s FAILED, see $dir.log" >&2; return 1; }
  # The run's own summary lines (the same for train_node and pd_train_sim).
  local last
  last="$(grep -a 'success over the last' "$dir.log" | tail -1 | sed 's/.*success over/success over/')"
  last="$last; $(grep -a 'greedy run:' "$dir.log" | tail -1 | sed 's/.*greedy run:/greedy run:/')"
  echo "experiment: $w $a seed $s: ${last:0:160} ($((SECONDS - t0)) s)"
}
export -f run_one
export out here bin ros episodes config reward sim_offset ends

if $ros; then jobs=1; fi
t_start=$SECONDS
echo "$plan" | xargs -P "$jobs" -L 1 bash -c 'run_one "$@"' _
t_train=$((SECONDS - t_start))

all=()
for w in $worlds; do
  all+=("$out/$w"/*_seed*/)
done
# One comparison over every run: each world's figures and Fig. 16 (steps.png), all worlds in one.
"$bin/pd_report" compare --out "$out/compare" "${all[@]}" > /dev/null
"$bin/pd_report" table --out "$out/results.md" "${all[@]}" > /dev/null
echo "experiment: $(echo "$plan" | wc -l) runs ($jobs at a time) in ${t_train} s of training, $((SECONDS - t_start)) s with figures and tables (runs kept from before count as 0 s)"
echo "experiment: figures in $out/compare, tables in $out/results.md"
