#!/usr/bin/python3
"""scripts/episode_ends.py on a made-up experiment: it counts only the runs
that converged, only from their convergence episode on, and the collisions
near random actions and around the points asked for. Run by scripts/test.sh
as

    bash scripts/env.sh /usr/bin/python3 tests/episode_ends.py
"""

import contextlib
import io
import json
import os
import shutil
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import episode_ends  # noqa: E402

HEADER = "episode,outcome,steps,end_x,end_y,end_yaw,steps_since_random\n"


def write_run(out, world, seed, convergence, rows):
    run = os.path.join(out, world, "pro_dueling_seed%d" % seed)
    os.makedirs(run)
    with open(os.path.join(run, "summary.json"), "w") as f:
        json.dump({"convergence_episode": convergence}, f)
    with open(run + ".ends.csv", "w") as f:
        f.write(HEADER + "".join(rows))


class EpisodeEnds(unittest.TestCase):
    def setUp(self):
        self.out = tempfile.mkdtemp(prefix="pd_episode_ends_")

    def tearDown(self):
        shutil.rmtree(self.out, ignore_errors=True)

    def table(self, *args):
        text = io.StringIO()
        with contextlib.redirect_stdout(text):
            episode_ends.main([self.out, *args])
        return text.getvalue()

    def test_counts_after_convergence_only(self):
        write_run(self.out, "mixed2", 1, 2, [
            "0,collision,10,0.5,-1.5,0,0\n",      # before convergence: not counted
            "1,collision,10,0.5,-1.5,0,0\n",
            "2,collision,90,0.6,-1.4,0,1\n",      # within 3 and 10, near (0.5, -1.5)
            "3,collision,90,0.4,-1.6,0,7\n",      # within 10, near (0.5, -1.5)
            "4,collision,90,2.0,2.0,0,50\n",      # greedy, elsewhere
            "5,collision,90,2.0,2.0,0,\n",        # no random action at all
            "6,timeout,400,0.0,0.0,0,3\n",
            "7,goal,250,2.5,2.0,0,12\n",
        ])
        # Never converged: left out, and said so.
        write_run(self.out, "mixed2", 2, None, ["0,collision,5,0.5,-1.5,0,0\n"])
        text = self.table("--around", "0.5,-1.5")
        row = [l for l in text.splitlines() if l.startswith("| mixed2 |")]
        self.assertEqual(len(row), 1, text)
        cells = [c.strip() for c in row[0].strip("|").split("|")]
        self.assertEqual(cells, ["mixed2", "1 (+1 not converged)", "4", "1", "25 %", "50 %", "2 (50 %)"])
        self.assertIn("14 % within 3, 40 % within 10", text)
        self.assertNotIn("| discrete |", text, "worlds without runs are left out")

    def test_a_broken_file_is_named(self):
        write_run(self.out, "u_shape", 3, 0, ["zero,collision,10,1,1,0,0\n"])
        with self.assertRaises(SystemExit) as e:
            self.table()
        self.assertIn("pro_dueling_seed3.ends.csv", str(e.exception))


if __name__ == "__main__":
    unittest.main()
