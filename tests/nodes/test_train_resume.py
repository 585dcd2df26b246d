#!/usr/bin/python3
"""Starts train_node, kills it with SIGKILL after a few episodes, resumes it,
and checks that episodes.csv holds every episode exactly once."""

import csv
import os
import shutil
import signal
import subprocess
import tempfile
import time
import unittest

import rospkg
import rospy
import rostest

EPISODES = 40


def rows(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(f) if r.get("outcome")]


def start_trainer(root, run_dir, resume):
    node = os.path.join(root, "nodes", "train_node")
    args = [
        node,
        "__name:=train_node_under_test",
        "_task:=open",
        "_tasks_file:=" + os.path.join(root, "tests", "fixtures", "tasks_easy.yaml"),
        "_config:=" + os.path.join(root, "tests", "fixtures", "agent_easy.yaml"),
        "_episodes:=%d" % EPISODES,
        "_run_dir:=" + run_dir,
        "_resume:=" + ("true" if resume else "false"),
        "_plots:=false",
        "_evaluate:=false",
        "_package_root:=" + root,
    ]
    return subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)


class ResumeAfterKill(unittest.TestCase):
    def test_every_episode_exactly_once(self):
        root = rospkg.RosPack().get_path("pro_dueling")
        run_dir = tempfile.mkdtemp(prefix="pd_resume_")
        csv_path = os.path.join(run_dir, "episodes.csv")
        try:
            first = start_trainer(root, run_dir, resume=False)
            deadline = time.time() + 120
            while len(rows(csv_path)) < 8 and time.time() < deadline:
                self.assertIsNone(first.poll(), "train_node exited early")
                time.sleep(0.05)
            first.send_signal(signal.SIGKILL)
            first.wait()
            killed_at = len(rows(csv_path))
            self.assertGreaterEqual(killed_at, 8)
            self.assertLess(killed_at, EPISODES, "the run finished before the kill")

            second = start_trainer(root, run_dir, resume=True)
            self.assertEqual(second.wait(timeout=300), 0, "resumed train_node failed")
            episodes = [int(r["episode"]) for r in rows(csv_path)]
            self.assertEqual(episodes, list(range(EPISODES)))
        finally:
            shutil.rmtree(run_dir, ignore_errors=True)


if __name__ == "__main__":
    rospy.init_node("test_train_resume")
    rostest.rosrun("pro_dueling", "train_resume", ResumeAfterKill)
