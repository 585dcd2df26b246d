#!/usr/bin/env bash
# The ablation study of the README: Pro-Dueling on the four paper worlds with
# the paper's episode counts, one scripts/experiment.sh per row file in
# config/ablation/, then one table (DIR/ablation.md) with a row per variant
# and a column per world.
#
#   bash scripts/ablation.sh [--out DIR] [--seeds "1 2 3 4 5"] [--jobs 2] [ROW ...]
#
# ROW names a file config/ablation/ROW.yaml (default: all of them, in the
# order below). Two kinds of rows: `paper+X` is the paper's protocol read
# literally plus one change X; `final-X` is the shipped config/agent.yaml
# minus change X (session 23's file, without session 27's streak trigger). Runs that finished before are kept (experiment.sh resumes),
# so an interrupted study continues where it stopped.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$here/runs/ablation"
seeds="1 2 3 4 5"
jobs=2
rows=()
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --seeds) seeds="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    -h|--help) sed -n 2,14p "$0"; exit 0 ;;
    --*) echo "ablation.sh: unknown option '$1' (try --help)" >&2; exit 2 ;;
    *) rows+=("$1"); shift ;;
  esac
done
if ((${#rows[@]} == 0)); then
  rows=(paper paper+eps_step paper+n_step3 paper+replay100k paper+goal1000 paper+after_convergence paper+hindsight
        paper+holds paper+late_floor paper+restart
        final final-eps_step final-n_step3 final-replay100k final-goal1000 final-after_convergence final-from_goals
        final-hindsight final-holds final-late_floor final-restart)
fi
for r in "${rows[@]}"; do
  [ -f "$here/config/ablation/$r.yaml" ] || { echo "ablation.sh: no config/ablation/$r.yaml" >&2; exit 2; }
done
table_args=()
for r in "${rows[@]}"; do
  echo "ablation: $r"
  bash "$here/scripts/experiment.sh" --out "$out/$r" --seeds "$seeds" --algorithms pro_dueling \
    --jobs "$jobs" --config "$here/config/ablation/$r.yaml" | grep -E '^experiment: [0-9]+ runs' || true
  table_args+=("$r=$out/$r")
done
"$here/target/${PRO_DUELING_PROFILE:-release}/pd_report" ablation --out "$out/ablation.md" "${table_args[@]}"
echo "ablation: table in $out/ablation.md"
cat "$out/ablation.md"
