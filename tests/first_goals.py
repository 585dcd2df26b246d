#!/usr/bin/python3
"""scripts/first_goals.py on made-up run directories: the first goal, the
misses before it, the longest timeout streak and where it reached N, and a
broken run named. Run by scripts/test.sh as

    bash scripts/env.sh /usr/bin/python3 tests/first_goals.py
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
import first_goals  # noqa: E402


def make_run(root, name, outcomes):
    run = os.path.join(root, name)
    os.makedirs(run)
    with open(os.path.join(run, "episodes.csv"), "w") as f:
        f.write("episode,steps,return,outcome\n")
        for i, o in enumerate(outcomes):
            f.write(f"{i},400,0,{o}\n")
    return run


class FirstGoals(unittest.TestCase):
    def setUp(self):
        self.root = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.root)

    def test_streak_before_the_first_goal(self):
        # 2 collisions, 3 timeouts, a collision, 4 timeouts, the goal, 9 timeouts.
        outcomes = ["collision"] * 2 + ["timeout"] * 3 + ["collision"] + ["timeout"] * 4 + ["goal"] + ["timeout"] * 9
        run = make_run(self.root, "a", outcomes)
        self.assertEqual(first_goals.first_goal(run, streak=4), (11, 7, 3, 4, 10))
        self.assertEqual(first_goals.first_goal(run, streak=5), (11, 7, 3, 4, None))

    def test_no_goal_and_the_command_line(self):
        run = make_run(self.root, "b", ["timeout"] * 6 + ["collision"])
        self.assertEqual(first_goals.first_goal(run, streak=6), (None, 6, 1, 6, 6))
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            self.assertEqual(first_goals.main(["--streak", "6", run]), 0)
        self.assertIn("first goal none; before it 6 timeouts, 1 collisions; longest timeout streak 6; "
                      "6 in a row after episode 6", out.getvalue())

    def test_a_broken_run_is_named(self):
        broken = os.path.join(self.root, "c")
        os.makedirs(broken)
        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            self.assertEqual(first_goals.main([broken]), 1)
        self.assertIn(os.path.join(broken, "episodes.csv"), err.getvalue())


if __name__ == "__main__":
    unittest.main()
