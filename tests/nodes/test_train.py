#!/usr/bin/python3
"""Waits for train_node's run directory to be finished, then checks it."""

import csv
import json
import os
import time
import unittest

import rospy
import rostest


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


class TrainOverRos(unittest.TestCase):
    def test_learns_and_writes_the_run_directory(self):
        run_dir = rospy.get_param("~run_dir")
        episodes = int(rospy.get_param("~episodes"))
        summary = os.path.join(run_dir, "summary.json")
        deadline = time.time() + 360
        while not os.path.exists(summary) and time.time() < deadline and not rospy.is_shutdown():
            time.sleep(0.5)
        self.assertTrue(os.path.exists(summary), "train_node wrote no summary.json in 360 s")
        rows = read_rows(os.path.join(run_dir, "episodes.csv"))
        self.assertEqual([int(r["episode"]) for r in rows], list(range(episodes)))
        last = [r["outcome"] for r in rows[-10:]]
        # Lockstep + fixed seeds make this run the same every time (6 of 10
        # goals on this machine); most of the last 10 must reach the goal.
        self.assertGreaterEqual(last.count("goal"), 6, "last 10 outcomes: %s" % last)
        with open(summary) as f:
            s = json.load(f)
        self.assertEqual(s["greedy"]["outcome"], "goal", s["greedy"])
        for name in ("model.safetensors", "config.yaml", "eval_path.csv", "world_2d.json"):
            self.assertTrue(os.path.exists(os.path.join(run_dir, name)), name)
        self.assertTrue(os.listdir(os.path.join(run_dir, "plots")), "no plots")


if __name__ == "__main__":
    rospy.init_node("test_train")
    rostest.rosrun("pro_dueling", "train", TrainOverRos)
