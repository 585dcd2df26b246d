#!/usr/bin/env bash
# Greedy success of trained models on tasks: each run directory's
# model.safetensors drives each task N times (pd_train_sim drive, seeds
# 1..N; a dynamic task's motions, and every task's laser noise, follow the
# seed), at most MAX steps per drive. One line per (run, task).
#
#   bash scripts/drive_eval.sh [--tasks "mixed1 mixed1_dynamic"] [--drives 20] [--max-steps 400] RUN_DIR...
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
tasks="mixed1 mixed1_dynamic"; drives=20; max_steps=400
while [ $# -gt 0 ]; do
  case "$1" in
    --tasks) tasks="$2"; shift 2 ;;
    --drives) drives="$2"; shift 2 ;;
    --max-steps) max_steps="$2"; shift 2 ;;
    -h|--help) sed -n 2,7p "$0"; exit 0 ;;
    -*) echo "drive_eval.sh: unknown option '$1' (try --help)" >&2; exit 2 ;;
    *) break ;;
  esac
done
[ $# -gt 0 ] || { echo "drive_eval.sh: give at least one run directory" >&2; exit 2; }
bin="$here/target/${PRO_DUELING_PROFILE:-release}/pd_train_sim"
[ -x "$bin" ] || { echo "drive_eval.sh: $bin is missing; run bash scripts/setup.sh first" >&2; exit 1; }
for run in "$@"; do
  [ -f "$run/model.safetensors" ] || { echo "drive_eval.sh: $run has no model.safetensors" >&2; exit 1; }
  for task in $tasks; do
    goals=0; steps=0
    for s in $(seq 1 "$drives"); do
      # Standing temporary obstacles (the corridor's) appear after 10 steps, as in navigate.launch.
      out="$("$bin" drive --model "$run" --task "$task" --seed "$s" --max-steps "$max_steps" 2>/dev/null)"
      if grep -q '"outcome": "goal"' <<<"$out"; then
        goals=$((goals + 1)); steps=$((steps + $(grep -m1 '"steps"' <<<"$out" | tr -dc 0-9)))
      fi
    done
    mean="-"; [ "$goals" -gt 0 ] && mean=$((steps / goals))
    echo "$run on $task: $goals/$drives goals, mean steps $mean"
  done
done
