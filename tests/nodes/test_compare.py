#!/usr/bin/python3
"""roslaunch pro_dueling compare.launch with a few episodes: it ends by
itself, with both run directories and the comparison figures and table."""

import csv
import json
import os
import shutil
import subprocess
import tempfile
import unittest

import rostest

EPISODES = 4


class CompareLaunch(unittest.TestCase):
    def test_trains_both_and_draws_them_together(self):
        out = tempfile.mkdtemp(prefix="pd_compare_")
        try:
            log = os.path.join(out, "roslaunch.log")
            with open(log, "w") as f:
                rc = subprocess.call(
                    ["roslaunch", "pro_dueling", "compare.launch", "task:=discrete",
                     "episodes:=%d" % EPISODES, "seed:=3", "out:=" + out],
                    stdout=f, stderr=subprocess.STDOUT, timeout=300)
            text = open(log).read()
            self.assertEqual(rc, 0, text[-3000:])
            for alg in ("pro_dueling", "dqn"):
                run = os.path.join(out, "discrete", "%s_seed3" % alg)
                with open(os.path.join(run, "summary.json")) as f:
                    summary = json.load(f)
                self.assertEqual(summary["episodes"], EPISODES, run)
                self.assertEqual(summary["algorithm"], alg)
                self.assertEqual(summary["seed"], 3)
                for name in ("model.safetensors", "model_last.safetensors", "eval_path.csv"):
                    self.assertTrue(os.path.isfile(os.path.join(run, name)), name)
                # The greedy run at the end of training (trainer.eval_every).
                with open(os.path.join(run, "evals.csv"), newline="") as f:
                    evals = list(csv.DictReader(f))
                self.assertEqual([int(r["episode"]) for r in evals], [EPISODES])
            cmp_dir = os.path.join(out, "discrete", "compare")
            table = open(os.path.join(cmp_dir, "table.md")).read().lower().replace("-", "_")
            self.assertIn("pro_dueling", table)
            self.assertIn("dqn", table)
            pngs = [f for f in os.listdir(cmp_dir) if f.endswith(".png")]
            self.assertTrue(any(p.startswith("reward") for p in pngs), pngs)
            self.assertTrue(any(p.startswith("paths") for p in pngs), pngs)
            # Both trainings ran at once, each against its own simulator.
            self.assertIn("pro_dueling/train_node", text)
            self.assertIn("dqn/train_node", text)
        finally:
            shutil.rmtree(out, ignore_errors=True)


if __name__ == "__main__":
    rostest.rosrun("pro_dueling", "compare", CompareLaunch)
