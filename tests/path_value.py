#!/usr/bin/python3
"""scripts/path_value.py on made-up run directories: the discounted Eq. 5
return of a greedy path, its share of steps facing the goal, the waiting
value C / (1 - gamma), and a broken run named. Run by scripts/test.sh as

    bash scripts/env.sh /usr/bin/python3 tests/path_value.py
"""

import contextlib
import io
import os
import shutil
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import path_value  # noqa: E402

CONFIG = """task:
  goal: [2.0, 0.0]
rl:
  agent:
    gamma: 0.5
  reward:
    heading: 1.0
    goal: 100.0
    collision: -200.0
"""


def write_run(root, name, outcome, poses):
    run = os.path.join(root, name)
    os.makedirs(run)
    with open(os.path.join(run, "config.yaml"), "w") as f:
        f.write(CONFIG)
    with open(os.path.join(run, "eval_path.csv"), "w") as f:
        f.write("step,x,y,yaw,outcome\n")
        for i, (x, y, yaw) in enumerate(poses):
            f.write("%d,%s,%s,%s,%s\n" % (i, x, y, yaw, outcome))
    return run


class PathValue(unittest.TestCase):
    def setUp(self):
        self.root = tempfile.mkdtemp(prefix="pd_path_value_")

    def tearDown(self):
        shutil.rmtree(self.root, ignore_errors=True)

    def test_discounted_return_of_a_path(self):
        # Start, then facing the goal (+1), facing away (-1), facing it (+1)
        # and there: 1 - 0.5 + 0.25 + 0.25 * 100 = 25.75.
        run = write_run(self.root, "a", "goal", [(0, 0, 0), (0.5, 0, 0), (1.0, 0, 3.1), (1.9, 0, 0)])
        n, share, outcome, value, wait = path_value.path_value(run)
        self.assertEqual((n, outcome), (3, "goal"))
        self.assertAlmostEqual(share, 2 / 3)
        self.assertAlmostEqual(value, 25.75)
        self.assertAlmostEqual(wait, 2.0, msg="C / (1 - gamma)")
        # Valued with another goal reward: 0.75 + 0.25 * 1000.
        self.assertAlmostEqual(path_value.path_value(run, 1000.0)[3], 250.75)
        # A collision ends with r_collide: 1 + 0.5 * -1 - 0.5 * 200 = -99.5.
        run = write_run(self.root, "b", "collision", [(0, 0, 0), (0.5, 0, 0), (1.0, 0, 3.1)])
        self.assertAlmostEqual(path_value.path_value(run)[3], -99.5)

    def test_the_table_and_a_broken_run(self):
        good = write_run(self.root, "a", "goal", [(0, 0, 0), (1.9, 0, 0)])
        text = io.StringIO()
        with contextlib.redirect_stdout(text):
            self.assertEqual(path_value.main([good]), 0)
        self.assertIn("| %s | 1 | 100 %% | goal | 101.0 | 2.0 |" % good, text.getvalue())
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            self.assertEqual(path_value.main(["--r-goal", "many", good]), 2)
        text = io.StringIO()
        with contextlib.redirect_stdout(text):
            self.assertEqual(path_value.main(["--r-goal", "10", good]), 0)
        self.assertIn("| goal | 11.0 |", text.getvalue())
        broken = write_run(self.root, "c", "goal", [(0, 0, 0)])
        err = io.StringIO()
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
            self.assertEqual(path_value.main([broken]), 1)
        self.assertIn("c/eval_path.csv: no step after the start", err.getvalue())


if __name__ == "__main__":
    unittest.main()
