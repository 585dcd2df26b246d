#!/usr/bin/env python3
"""Where the training episodes of an experiment ended, after convergence.

    bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling --episode-ends --out DIR
    python3 scripts/episode_ends.py DIR [--algorithm pro_dueling] [--epsilon 0.05]
                                        [--around X,Y ...] [--half-side 0.25]

For each world of DIR, over the runs of one algorithm that converged (their
summary.json's convergence_episode), from that episode on: the collisions and
timeouts, and the share of collisions that came within 3 and within 10 actions
of a random one (steps_since_random below 3 or 10). If collisions did not
depend on exploration, those shares would be 1 - (1 - epsilon)^3 and
1 - (1 - epsilon)^10, printed below the table, with epsilon the floor of the
schedule (agent.exploration.end, 0.05 shipped).

--around X,Y (repeatable) also counts the collisions that ended in the square
of half-side --half-side metres around each point, per world.

The README's bullet "What the collisions after convergence are" was made with
it. Only the standard library: any python3 runs it.
"""

import argparse
import csv
import glob
import json
import os
import re
import sys

WORLDS = ["discrete", "u_shape", "mixed1", "mixed2"]


def point(text):
    try:
        x, y = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not X,Y in metres")
    return x, y


def runs(out, world, algorithm):
    """(seed, ends.csv path, run directory) of each run with an ends file, by seed."""
    found = []
    for path in glob.glob(os.path.join(out, world, f"{algorithm}_seed*.ends.csv")):
        m = re.search(r"_seed(\d+)\.ends\.csv$", path)
        if m:
            found.append((int(m.group(1)), path, path[: -len(".ends.csv")]))
    return sorted(found)


def summarize(out, world, algorithm, around, half_side):
    """Counts over the converged runs of one world, or None without runs."""
    counts = {"runs": 0, "unconverged": 0, "collisions": 0, "timeouts": 0, "within3": 0, "within10": 0}
    near = [0] * len(around)
    listed = runs(out, world, algorithm)
    if not listed:
        return None
    for _seed, ends, run in listed:
        summary = os.path.join(run, "summary.json")
        try:
            with open(summary) as f:
                conv = json.load(f)["convergence_episode"]
        except (OSError, ValueError, KeyError) as e:
            sys.exit(f"episode_ends.py: {summary}: {e}")
        if conv is None:
            counts["unconverged"] += 1
            continue
        counts["runs"] += 1
        with open(ends, newline="") as f:
            for row in csv.DictReader(f):
                try:
                    if int(row["episode"]) < conv:
                        continue
                    if row["outcome"] == "timeout":
                        counts["timeouts"] += 1
                    if row["outcome"] != "collision":
                        continue
                    counts["collisions"] += 1
                    k = row["steps_since_random"]
                    if k != "":
                        counts["within3"] += int(k) < 3
                        counts["within10"] += int(k) < 10
                    if row["end_x"] != "":
                        x, y = float(row["end_x"]), float(row["end_y"])
                        for i, (px, py) in enumerate(around):
                            near[i] += abs(x - px) <= half_side and abs(y - py) <= half_side
                except (KeyError, ValueError) as e:
                    sys.exit(f"episode_ends.py: {ends}: row {row}: {e}")
    return counts, near


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("out", help="the experiment's --out DIR")
    p.add_argument("--algorithm", default="pro_dueling")
    p.add_argument("--epsilon", type=float, default=0.05, help="the exploration floor of the runs")
    p.add_argument("--around", type=point, action="append", default=[], metavar="X,Y")
    p.add_argument("--half-side", type=float, default=0.25, metavar="M")
    a = p.parse_args(argv)
    share = lambda n, k: f"{100 * k / n:.0f} %" if n else "–"
    rows = []
    for w in WORLDS:
        s = summarize(a.out, w, a.algorithm, a.around, a.half_side)
        if s is None:
            continue
        c, near = s
        n = c["collisions"]
        cells = [
            w,
            f"{c['runs']}" + (f" (+{c['unconverged']} not converged)" if c["unconverged"] else ""),
            str(n),
            str(c["timeouts"]),
            share(n, c["within3"]),
            share(n, c["within10"]),
        ] + [f"{k} ({share(n, k)})" for k in near]
        rows.append(cells)
    if not rows:
        sys.exit(f"episode_ends.py: no {a.algorithm}_seed*.ends.csv under {a.out}/WORLD/ (run experiment.sh with --episode-ends)")
    head = ["world", "converged runs", "collisions after convergence", "timeouts after convergence",
            "collisions within 3 actions of a random one", "within 10"]
    head += [f"collisions around ({x:g}, {y:g})" for x, y in a.around]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for r in rows:
        print("| " + " | ".join(r) + " |")
    e = a.epsilon
    print(f"\nIndependent of exploration at epsilon {e:g}: {100 * (1 - (1 - e) ** 3):.0f} % within 3, "
          f"{100 * (1 - (1 - e) ** 10):.0f} % within 10.")


if __name__ == "__main__":
    main()
