#!/usr/bin/python3
"""A missing or broken model: navigate_node exits non-zero with one line on
stderr naming the file (and, for a run directory, the files it looked for)."""

import os
import subprocess
import tempfile
import unittest

import rospy
import rostest

from pd_testlib import package_root


class BadModel(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_navigate_bad_model")
        cls.tmp = tempfile.mkdtemp(prefix="pd_bad_model_")
        cls.n = 0

    def run_node(self, model):
        BadModel.n += 1
        node = os.path.join(package_root(), "nodes", "navigate_node")
        args = [node, "__name:=bad_navigate_%d" % self.n, "_goal:=[1.0, 0.0]"]
        if model is not None:
            args.append("_model:=" + model)
        p = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=60, text=True)
        return p.returncode, [l for l in p.stderr.splitlines() if l.strip()]

    def check(self, model, words):
        rc, lines = self.run_node(model)
        self.assertNotEqual(rc, 0, "navigate_node accepted %s" % model)
        self.assertEqual(len(lines), 1, "expected one line on stderr, got %r" % lines)
        for w in words:
            self.assertIn(w, lines[0])

    def test_missing_file(self):
        path = os.path.join(self.tmp, "nothing.safetensors")
        self.check(path, [path, "not found"])

    def test_broken_file(self):
        path = os.path.join(self.tmp, "broken.safetensors")
        with open(path, "wb") as f:
            f.write(b"\x08\x00\x00\x00\x00\x00\x00\x00{broken!")
        self.check(path, [path])

    def test_run_directory_without_model(self):
        run = os.path.join(self.tmp, "run")
        os.makedirs(run)
        self.check(run, [run, "model.safetensors"])

    def test_no_model_given(self):
        self.check(None, ["~model"])


if __name__ == "__main__":
    rostest.rosrun("pro_dueling", "navigate_bad_model", BadModel)
