#!/usr/bin/python3
"""Waits for train_node's run directory to be finished, then checks it."""

import csv
import json
import os
import subprocess
import tempfile
import time
import unittest

import rospkg
import rospy
import rostest

# What an episode's learning is made of; wall-clock columns are left out.
SAME = ("episode", "steps", "return", "outcome", "epsilon", "mean_loss")


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def wait_for_summary(run_dir, timeout=360):
    summary = os.path.join(run_dir, "summary.json")
    deadline = time.time() + timeout
    while not os.path.exists(summary) and time.time() < deadline and not rospy.is_shutdown():
        time.sleep(0.5)
    return summary


class TrainOverRos(unittest.TestCase):
    def test_in_process_run_is_the_same_run(self):
        """The ROS loop (sim_node + train_node over topics and services) and
        the in-process loop (SimEnv, no ROS) give the same episodes, loss for
        loss, for the same seeds: what the fast in-process experiments
        measure is what a ROS run would."""
        run_dir = rospy.get_param("~run_dir")
        self.assertTrue(os.path.exists(wait_for_summary(run_dir)), "train_node wrote no summary.json")
        root = rospkg.RosPack().get_path("pro_dueling")
        exe = os.path.join(root, "target", os.environ.get("PRO_DUELING_PROFILE", "release"), "pd_train_sim")
        out = tempfile.mkdtemp(prefix="pd_train_sim_")
        subprocess.run(
            [exe, "train", "--out", out, "--task", "open",
             "--tasks", os.path.join(root, "tests/fixtures/tasks_easy.yaml"),
             "--config", os.path.join(root, "tests/fixtures/agent_easy.yaml"),
             "--sim-seed", str(rospy.get_param("~sim_seed")),
             "--episode-ends", os.path.join(out, "ends.csv")],
            check=True, stdout=subprocess.DEVNULL, timeout=300)
        ros = [[r[k] for k in SAME] for r in read_rows(os.path.join(run_dir, "episodes.csv"))]
        local = [[r[k] for k in SAME] for r in read_rows(os.path.join(out, "episodes.csv"))]
        self.assertEqual(len(ros), len(local))
        for a, b in zip(ros, local):
            self.assertEqual(a, b, "first different episode (ROS vs in-process)")
        # train_node's ~episode_ends: the same rows as pd_train_sim's
        # --episode-ends. The end poses agree to rounding only: over ROS the
        # heading comes back from the odometry's quaternion (1e-14 rad off).
        ros_ends = read_rows(run_dir + ".ends.csv")
        local_ends = read_rows(os.path.join(out, "ends.csv"))
        self.assertEqual(len(ros_ends), len(ros))
        self.assertEqual(len(local_ends), len(ros))
        pose = ("end_x", "end_y", "end_yaw")
        for a, b in zip(ros_ends, local_ends):
            self.assertTrue(all(a[k] for k in pose), "end pose missing: %s" % a)
            self.assertEqual({k: v for k, v in a.items() if k not in pose},
                             {k: v for k, v in b.items() if k not in pose}, "episode ends differ (ROS vs in-process)")
            for k in pose:
                self.assertAlmostEqual(float(a[k]), float(b[k]), places=9, msg="%s of episode %s" % (k, a["episode"]))

    def test_learns_and_writes_the_run_directory(self):
        run_dir = rospy.get_param("~run_dir")
        episodes = int(rospy.get_param("~episodes"))
        summary = wait_for_summary(run_dir)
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
