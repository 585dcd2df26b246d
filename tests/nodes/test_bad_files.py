#!/usr/bin/python3
"""A missing or broken world or robot file: sim_node exits non-zero with one
line naming the file and the problem."""

import os
import subprocess
import tempfile
import unittest

import rospy
import rostest

from pd_testlib import package_root

GOOD_ROBOT = os.path.join(package_root(), "urdf", "pro_dueling_burger.urdf")
GOOD_WORLD = os.path.join(package_root(), "worlds", "empty.world")


class BadFiles(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_bad_files")
        cls.tmp = tempfile.mkdtemp(prefix="pd_bad_files_")
        cls.n = 0

    def run_node(self, world, robot):
        BadFiles.n += 1
        node = os.path.join(package_root(), "nodes", "sim_node")
        args = [node, "__name:=bad_sim_%d" % self.n, "_mode:=lockstep", "_world:=" + world, "_robot:=" + robot]
        p = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=60, text=True)
        lines = [l for l in p.stderr.splitlines() if l.strip()]
        return p.returncode, lines

    def check(self, world, robot, path, words):
        rc, lines = self.run_node(world, robot)
        self.assertNotEqual(rc, 0, "sim_node accepted %s" % path)
        self.assertEqual(len(lines), 1, "expected one line on stderr, got %r" % lines)
        self.assertIn(path, lines[0])
        for w in words:
            self.assertIn(w, lines[0].lower())

    def write(self, name, text):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_missing_world(self):
        path = os.path.join(self.tmp, "nowhere.world")
        self.check(path, GOOD_ROBOT, path, ["not found"])

    def test_missing_world_by_name(self):
        rc, lines = self.run_node("no_such_world", GOOD_ROBOT)
        self.assertNotEqual(rc, 0)
        self.assertEqual(len(lines), 1, lines)
        self.assertIn(os.path.join("worlds", "no_such_world.world"), lines[0])

    def test_broken_world(self):
        path = self.write("broken.world", "<sdf version='1.6'><world name='w'><model name='m'>\n")
        self.check(path, GOOD_ROBOT, path, [])

    def test_missing_robot(self):
        path = os.path.join(self.tmp, "nobody.urdf")
        self.check(GOOD_WORLD, path, path, ["not found"])

    def test_broken_robot(self):
        path = self.write("broken.urdf", "<robot name='r'><link name='a'/><joint name='j' type='fixed'>\n")
        self.check(GOOD_WORLD, path, path, [])


if __name__ == "__main__":
    rostest.rosrun("pro_dueling", "bad_files", BadFiles)
