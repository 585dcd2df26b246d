#!/usr/bin/python3
"""How each run came to its first goal: the misses before it, and the longest
streak of timeouts among them, the heading-reward trap's signature that
trainer.hindsight_after_timeouts acts on (README, "What changed in session 27").

    /usr/bin/python3 scripts/first_goals.py [--streak N] RUN [RUN ...]

For each run directory (pd_train_sim train or train_node; episodes.csv), one
line: the first training episode that reached the goal (1-based, as the log
counts; "none" when none did), the timeouts and collisions before it, the
longest run of timeouts in a row before it, and the episode after which that
streak first reached N (default 20: from the next episode on the shipped
rescue relabels; "-" when it never did). The README's streak figures were
made with it, over runs of `pd_train_sim train --episodes 150`.
"""

import csv
import os
import sys


def first_goal(run, streak=20):
    """(first goal episode or None, timeouts before, collisions before,
    longest timeout streak before, episode the streak reached `streak` or None)."""
    path = os.path.join(run, "episodes.csv")
    try:
        with open(path, newline="") as f:
            outcomes = [row["outcome"] for row in csv.DictReader(f)]
    except (OSError, KeyError) as e:
        raise ValueError(f"{path}: no episodes with an outcome column ({e})") from e
    goal = next((i for i, o in enumerate(outcomes) if o == "goal"), None)
    before = outcomes if goal is None else outcomes[:goal]
    longest = run_len = 0
    reached = None
    for i, o in enumerate(before):
        run_len = run_len + 1 if o == "timeout" else 0
        longest = max(longest, run_len)
        if reached is None and run_len >= streak:
            reached = i + 1
    return (None if goal is None else goal + 1, before.count("timeout"),
            before.count("collision"), longest, reached)


def main(argv):
    streak = 20
    if len(argv) >= 2 and argv[0] == "--streak":
        streak = int(argv[1])
        argv = argv[2:]
    if not argv or argv[0].startswith("-"):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    for run in argv:
        try:
            g, t, c, longest, reached = first_goal(run, streak)
        except ValueError as e:
            print(f"first_goals: {e}", file=sys.stderr)
            return 1
        print(f"{run}: first goal {g if g is not None else 'none'}; before it {t} timeouts, {c} collisions; "
              f"longest timeout streak {longest}; {streak} in a row after episode {reached if reached else '-'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
