#!/usr/bin/python3
"""Kills sim_node (SIGKILL) in the middle of a training episode and checks
that the run finishes with every episode in episodes.csv exactly once and
that the cut episode was given up.

The kill must land inside an episode: one that lands between two (while
train_node writes its checkpoint) costs no episode at all. Two earlier
versions of this test failed that way now and then: the first killed as
soon as a row appeared; the second on the third /cmd_vel after it, but
its callback (which read the CSV file each time, with an unbounded queue)
ran behind the trainer, so those three could be the previous episode's
last commands. Now the test arms once `kill_after_rows` rows are written,
waits (in its main loop) for the next row, then watches /odom with a
queue of one: the robot back at the task's start (the next episode's
teleport), then 0.1 m away from it (a few steps in) is the moment to kill.
An episode needs at least 2.0 m / 0.03 m, about 67 steps, to reach the goal
(the task starts 2.2 m from it in the open) and cannot collide that early."""

import csv
import os
import signal
import time
import unittest
import xmlrpc.client

import rosgraph
import rosnode
import rospy
import rostest
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Log

from pd_testlib import gazebo_msgs

LOG = []


def rows(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def sim_pid():
    """The pid of the process registered as sim_node (the simulator itself,
    not its supervisor), or None while none is registered."""
    try:
        uri = rosnode.get_api_uri(rosgraph.Master("/test_sim_crash"), "/sim_node", skip_cache=True)
        if not uri:
            return None
        code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/test_sim_crash")
        return pid if code == 1 else None
    except (OSError, rosnode.ROSNodeIOException, xmlrpc.client.Error):
        return None


def alive(pid):
    try:
        os.kill(pid, 0)
        return True
    except OSError:
        return False


class SimCrash(unittest.TestCase):
    def test_a_crash_costs_one_episode(self):
        run_dir = rospy.get_param("~run_dir")
        episodes = int(rospy.get_param("~episodes"))
        kill_after = int(rospy.get_param("~kill_after_rows"))
        csv_path = os.path.join(run_dir, "episodes.csv")
        # train_node's log lines, as rosout receives them (rosrust publishes
        # on /rosout; rosout republishes on /rosout_agg).
        for topic in ("/rosout", "/rosout_agg"):
            rospy.Subscriber(topic, Log, lambda m: LOG.append(m.msg))
        deadline = time.time() + 120
        while len(rows(csv_path)) < kill_after and time.time() < deadline and not rospy.is_shutdown():
            time.sleep(0.05)
        self.assertGreaterEqual(len(rows(csv_path)), kill_after, "training did not start")
        old = sim_pid()
        self.assertIsNotNone(old, "no sim_node registered")
        armed_at = len(rows(csv_path))
        start = (float(rospy.get_param("~start_x")), float(rospy.get_param("~start_y")))
        kill = {"phase": "wait_row", "rows": None}

        def on_odom(m):
            p = m.pose.pose.position
            d = ((p.x - start[0]) ** 2 + (p.y - start[1]) ** 2) ** 0.5
            if kill["phase"] == "wait_start" and d < 0.02:
                kill["phase"] = "wait_move"
            elif kill["phase"] == "wait_move" and d > 0.1:
                kill["phase"] = "killed"
                os.kill(old, signal.SIGKILL)

        sub = rospy.Subscriber("/odom", Odometry, on_odom, queue_size=1, tcp_nodelay=True)
        deadline = time.time() + 60
        while kill["phase"] != "killed" and time.time() < deadline and not rospy.is_shutdown():
            if kill["phase"] == "wait_row" and len(rows(csv_path)) > armed_at:
                kill["rows"] = len(rows(csv_path))
                kill["phase"] = "wait_start"
            time.sleep(0.005)
        sub.unregister()
        self.assertEqual(kill["phase"], "killed", "no episode began and moved after the armed one")
        killed_at = kill["rows"]
        # The supervisor starts a new simulator, which registers again.
        deadline = time.time() + 60
        new = None
        while time.time() < deadline and not rospy.is_shutdown():
            new = sim_pid()
            if new is not None and new != old and alive(new):
                break
            time.sleep(0.2)
        self.assertTrue(new is not None and new != old, "sim_node was not started again")
        # The run goes on to the end.
        summary = os.path.join(run_dir, "summary.json")
        deadline = time.time() + 200
        while not os.path.exists(summary) and time.time() < deadline and not rospy.is_shutdown():
            time.sleep(0.5)
        self.assertTrue(os.path.exists(summary), "the run did not finish after the crash")
        numbers = [int(r["episode"]) for r in rows(csv_path)]
        self.assertLess(killed_at, episodes, "the kill came after the last episode")
        self.assertEqual(numbers, list(range(episodes)), "every episode exactly once, in order")
        # The episode the crash cut short was given up (and run again), not
        # finished on the new simulator with the robot teleported.
        lost = [m for m in LOG if "lost" in m]
        self.assertTrue(lost, "train_node logged no lost episode")
        self.assertTrue(any("restarted" in m or "timed out" in m for m in lost), lost)
        # The restarted simulator started without the goal model; train_node
        # placed it again (it caches the placement while the clock runs on).
        _, srv = gazebo_msgs()
        rospy.wait_for_service("gazebo/get_model_state", timeout=30)
        goal = rospy.ServiceProxy("gazebo/get_model_state", srv.GetModelState)("goal", "world")
        self.assertTrue(goal.success, "the restarted simulator has no goal model")
        self.assertAlmostEqual(goal.pose.position.x, 1.0, places=6)
        self.assertAlmostEqual(goal.pose.position.y, 0.5, places=6)


if __name__ == "__main__":
    rospy.init_node("test_sim_crash")
    rostest.rosrun("pro_dueling", "sim_crash", SimCrash)
