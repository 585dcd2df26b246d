#!/usr/bin/python3
"""navigate_node drives a trained model to its goal against sim_node.

Runs beside `navigate.launch` (tests/navigate.test: lockstep, empty world;
tests/navigate_corridor.test: the corridor with temporary obstacles). Checks
the published result (outcome, steps, metres), that the latched
nav_msgs/Path holds the driven path (one pose per observation, ending at the
goal, the same length as the result says), that the robot stopped (in
lockstep: the one step of the final zero twist, then no more),
with `~send_goal` that goals come from move_base_simple/goal as rviz sends
them (and one in a foreign frame is refused), with `~result_file` that the
file holds the same result and its path CSV, and, when asked, that the task's obstacles were spawned and are in the
simulator. Private parameters say what to expect.
"""

import json
import math
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry, Path
from sensor_msgs.msg import LaserScan
from std_msgs.msg import String

from pd_testlib import Inbox, gazebo_msgs


class Navigate(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_navigate")
        cls.goal = rospy.get_param("~goal")
        cls.min_length = rospy.get_param("~min_length")
        cls.max_length = rospy.get_param("~max_length")
        cls.max_steps = rospy.get_param("~max_steps", 1000)
        cls.obstacles = rospy.get_param("~obstacles", [])
        cls.results, cls.paths, cls.scans, cls.odoms = Inbox(), Inbox(), Inbox(), Inbox()
        rospy.Subscriber("navigate_node/result", String, cls.results)
        rospy.Subscriber("navigate_node/path", Path, cls.paths)
        rospy.Subscriber("scan", LaserScan, cls.scans)
        rospy.Subscriber("odom", Odometry, cls.odoms)
        cls.refused_goal_moved = None
        if rospy.get_param("~send_goal", False):
            cls.send_goals()
        msg = cls.results.wait_for(lambda m: True, rospy.get_param("~timeout", 120.0))
        assert msg is not None, "navigate_node published no result"
        cls.result = json.loads(msg.data)
        r = cls.result
        print("navigate: %s after %d steps, %.3f m (straight line %.3f m)" % (
            r["outcome"], r["steps"], r["path_length_m"], r["straight_line_m"]))
        # Let messages still in flight on other connections arrive, then
        # watch for more: in lockstep nothing may follow the zero twist's step.
        time.sleep(1.5)
        cls.scans_settled = cls.scans.count()
        time.sleep(1.0)

    @classmethod
    def send_goals(cls):
        """As rviz's 2D Nav Goal tool: first in a frame the node must refuse,
        then in odom."""
        pub = rospy.Publisher("move_base_simple/goal", PoseStamped, queue_size=1, latch=True)
        assert cls.scans.wait_for(lambda m: True, 60) is not None, "no scan from sim_node"
        deadline = time.monotonic() + 30
        while pub.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        assert pub.get_num_connections() > 0, "navigate_node does not subscribe to move_base_simple/goal"
        goal = PoseStamped()
        goal.header.frame_id = "base_link"
        goal.pose.position.x, goal.pose.position.y = cls.goal
        goal.pose.orientation.w = 1.0
        before = cls.scans.count()
        pub.publish(goal)
        time.sleep(1.5)
        # Lockstep: any command would have produced a scan.
        cls.refused_goal_moved = cls.scans.count() - before if rospy.get_param("~lockstep", True) else 0
        goal.header.frame_id = "odom"
        pub.publish(goal)

    def test_goal_in_another_frame_is_refused(self):
        if self.refused_goal_moved is None:
            self.skipTest("~send_goal is not set: this launch gives the goal as a parameter")
        self.assertEqual(self.refused_goal_moved, 0, "a goal in base_link made the robot move")

    def final_path(self):
        # The path is published (latched) before the result.
        path = self.paths.last()
        self.assertIsNotNone(path, "no nav_msgs/Path on navigate_node/path")
        return path

    def test_goal_reached(self):
        r = self.result
        self.assertEqual(r["outcome"], "goal", r)
        self.assertGreater(r["steps"], 0)
        self.assertLessEqual(r["steps"], self.max_steps)
        self.assertLess(r["final_goal_distance_m"], r["goal_tolerance_m"])
        self.assertEqual(r["goal"], [float(v) for v in self.goal])
        self.assertGreaterEqual(r["path_length_m"], self.min_length, r)
        self.assertLessEqual(r["path_length_m"], self.max_length, r)
        # 0.15 m/s for 0.2 s per step: the path cannot be longer than that.
        self.assertLessEqual(r["path_length_m"], r["steps"] * 0.03 + 1e-6)
        self.assertGreater(r["smoothness"]["total_turning_rad"], 0.0)

    def test_path_is_the_driven_path(self):
        path, r = self.final_path(), self.result
        self.assertEqual(path.header.frame_id, r["frame"])
        self.assertEqual(len(path.poses), r["steps"] + 1, "start + one pose per step")
        pts = [(p.pose.position.x, p.pose.position.y) for p in path.poses]
        length = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(pts, pts[1:]))
        self.assertAlmostEqual(length, r["path_length_m"], places=6)
        end = pts[-1]
        self.assertLess(math.hypot(end[0] - self.goal[0], end[1] - self.goal[1]), r["goal_tolerance_m"])
        self.assertAlmostEqual(pts[0][0], r["start"]["x"], places=6)
        stamps = [p.header.stamp.to_sec() for p in path.poses]
        self.assertTrue(all(b > a for a, b in zip(stamps, stamps[1:])), "pose stamps must grow")

    def test_robot_stopped(self):
        odom = self.odoms.last()
        self.assertIsNotNone(odom)
        if not rospy.get_param("~lockstep", True):
            # Realtime: 1.5 s after the stop the wheels are at rest.
            self.assertLess(abs(odom.twist.twist.linear.x), 1e-3, "the robot still moves")
            return
        self.assertEqual(self.scans.count(), self.scans_settled, "the simulator kept stepping after the result")
        # The last scan is the one the final zero twist produced: one 0.2 s
        # period after the path's last pose.
        last_pose_t = self.final_path().poses[-1].header.stamp.to_sec()
        last_scan_t = self.scans.last().header.stamp.to_sec()
        self.assertAlmostEqual(last_scan_t, last_pose_t + 0.2, places=6)
        # Every drive command is 0.15 m/s. The wheels brake at 1 m/s^2 (the
        # URDF's wheelAcceleration), so after the final zero twist's one
        # period a wheel that turned at up to 0.27 m/s keeps at most 0.07 m/s:
        # at most 0.035 m/s for the base (and in lockstep time then stands
        # still). A robot still driving would report 0.15 m/s.
        self.assertLess(abs(odom.twist.twist.linear.x), 0.075, "the last command did not stop the robot")

    def test_result_file(self):
        path = rospy.get_param("~result_file", "")
        if not path:
            self.skipTest("~result_file is not set: this launch writes no result file")
        with open(path) as f:
            self.assertEqual(json.load(f), self.result)
        csv = path[: -len(".json")] + "_path.csv"
        with open(csv) as f:
            rows = [l.strip().split(",") for l in f if l.strip()]
        self.assertEqual(rows[0], ["step", "x", "y", "yaw", "outcome"])
        self.assertEqual(len(rows) - 1, self.result["steps"] + 1)
        self.assertEqual({r[4] for r in rows[1:]}, {"goal"})
        self.assertAlmostEqual(float(rows[-1][1]), self.result["end"]["x"], places=9)

    def test_obstacles_spawned(self):
        spawned = {o["name"]: o for o in self.result["obstacles"]}
        self.assertEqual(sorted(spawned), sorted(self.obstacles))
        if not self.obstacles:
            return
        for name, o in spawned.items():
            self.assertTrue(o["ok"], o)
            self.assertGreaterEqual(o["after_steps"], rospy.get_param("~spawn_after_steps"))
        msg, srv = gazebo_msgs()
        get = rospy.ServiceProxy("gazebo/get_model_state", srv.GetModelState)
        for name in self.obstacles:
            self.assertTrue(get(name, "world").success, "%s is not in the simulator" % name)


if __name__ == "__main__":
    rostest.rosrun("pro_dueling", "navigate", Navigate)
