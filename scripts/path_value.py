#!/usr/bin/python3
"""What a run's kept greedy path is worth under the reward it learnt, against
waiting in front of the goal for ever.

    /usr/bin/python3 scripts/path_value.py [--r-goal R] RUN [RUN ...]

For each run directory (pd_train_sim train or train_node): the steps of its
kept network's greedy path (eval_path.csv), the share of them that end facing
the goal (|theta_g| < pi/2, Eq. 5's +C), and the discounted return of the path,

    sum_t gamma^t r_t,   r_t = +-C each step, plus r_goal or r_collide at its end,

with gamma, C, r_goal and r_collide from the run's config.yaml (in reward
units, before reward.scale); --r-goal R values the path with r_goal R instead
(a path learnt under one goal reward, worth under another). The heading term alone, collected facing the goal
for ever with timeouts bootstrapped, is worth C / (1 - gamma): a path worth
less than that loses, for Eq. 5, to waiting. The README's bullet "A later
floor and a later heading term, session 22" was made with it.

Needs PyYAML (Debian's python3-yaml, which ROS brings): /usr/bin/python3.
"""

import csv
import math
import os
import sys

import yaml


def heading_sign(x, y, yaw, goal):
    """+1 when the goal is within pi/2 of the heading at (x, y, yaw), else -1."""
    b = math.atan2(goal[1] - y, goal[0] - x) - yaw
    b = math.atan2(math.sin(b), math.cos(b))
    return 1 if abs(b) < math.pi / 2 else -1


def path_value(run, r_goal=None):
    """(steps, share facing the goal, outcome, discounted return, waiting value);
    `r_goal` in place of the run's reward.goal when given."""
    with open(os.path.join(run, "config.yaml")) as f:
        cfg = yaml.safe_load(f)
    goal = cfg["task"]["goal"]
    gamma = cfg["rl"]["agent"]["gamma"]
    reward = cfg["rl"]["reward"]
    c = reward["heading"]
    with open(os.path.join(run, "eval_path.csv")) as f:
        rows = list(csv.DictReader(f))
    if len(rows) < 2:
        raise ValueError("%s/eval_path.csv: no step after the start" % run)
    outcome = rows[0]["outcome"]
    value, facing = 0.0, 0
    steps = rows[1:]
    for t, r in enumerate(steps):
        s = heading_sign(float(r["x"]), float(r["y"]), float(r["yaw"]), goal)
        facing += s > 0
        value += gamma**t * s * c
    goal_reward = reward["goal"] if r_goal is None else r_goal
    end = {"goal": goal_reward, "collision": reward["collision"]}.get(outcome, 0.0)
    value += gamma ** (len(steps) - 1) * end
    return len(steps), facing / len(steps), outcome, value, c / (1.0 - gamma)


def main(argv):
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if argv else 2
    r_goal = None
    if argv[0] == "--r-goal":
        try:
            r_goal = float(argv[1])
        except (IndexError, ValueError):
            print("path_value.py: --r-goal needs a number", file=sys.stderr)
            return 2
        argv = argv[2:]
    print("| run | steps | facing the goal | outcome | discounted return | waiting: C / (1 - gamma) |")
    print("|---|---|---|---|---|---|")
    for run in argv:
        try:
            n, share, outcome, value, wait = path_value(run, r_goal)
        except (OSError, KeyError, ValueError, TypeError) as e:
            print("path_value.py: %s: %s" % (run, e), file=sys.stderr)
            return 1
        print("| %s | %d | %.0f %% | %s | %.1f | %.1f |" % (run, n, 100 * share, outcome, value, wait))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
