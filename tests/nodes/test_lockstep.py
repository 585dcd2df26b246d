#!/usr/bin/python3
"""Lockstep protocol and Gazebo services of sim_node, from a stock rospy client.

Runs against `sim.launch mode:=lockstep world:=empty` (tests/lockstep.test):
one cmd_vel gives exactly one scan stamped one control period later; 100
steps at 0.15 m/s move 3.0 m +- 1 %; reset_simulation returns the robot to
its spawn pose and clears the trajectory; set_model_state teleports; a
spawned obstacle is in the next scan and delete_model removes it; unknown
model names fail politely; a NaN command never yields a NaN.
"""

import math
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Pose, Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan
from std_srvs.srv import Empty
from visualization_msgs.msg import MarkerArray

from pd_testlib import GAZEBO_MD5, Inbox, front_range, gazebo_msgs, stamp_ns, wait_until

PERIOD_NS = 200_000_000  # the URDF's laser runs at 5 Hz; ~control_period is unset
BOX_SDF = """<?xml version="1.0"?>
<sdf version="1.6">
  <model name="from_xml">
    <static>true</static>
    <link name="link">
      <pose>0 0 0.25 0 0 0</pose>
      <collision name="collision"><geometry><box><size>0.3 0.3 0.5</size></box></geometry></collision>
      <visual name="visual"><geometry><box><size>0.3 0.3 0.5</size></box></geometry></visual>
    </link>
  </model>
</sdf>
"""


class Lockstep(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_lockstep")
        cls.msg, cls.srv = gazebo_msgs()
        cls.scans, cls.odoms, cls.markers = Inbox(), Inbox(), Inbox()
        rospy.Subscriber("scan", LaserScan, cls.scans, tcp_nodelay=True)
        rospy.Subscriber("odom", Odometry, cls.odoms, tcp_nodelay=True)
        rospy.Subscriber("visualization_marker_array", MarkerArray, cls.markers)
        cls.cmd = rospy.Publisher("cmd_vel", Twist, queue_size=100)
        for name in ("reset_simulation", "spawn_sdf_model", "delete_model", "set_model_state", "get_model_state"):
            rospy.wait_for_service("gazebo/" + name, timeout=60)
        cls.reset = rospy.ServiceProxy("gazebo/reset_simulation", Empty)
        cls.spawn = rospy.ServiceProxy("gazebo/spawn_sdf_model", cls.srv.SpawnModel)
        cls.delete = rospy.ServiceProxy("gazebo/delete_model", cls.srv.DeleteModel)
        cls.set_state = rospy.ServiceProxy("gazebo/set_model_state", cls.srv.SetModelState)
        cls.get_state = rospy.ServiceProxy("gazebo/get_model_state", cls.srv.GetModelState)
        assert wait_until(lambda: cls.cmd.get_num_connections() > 0, 30), "sim_node never subscribed to cmd_vel"
        # The start-up observation is latched: it arrives on connection.
        assert cls.scans.wait_for(lambda m: True, 30) is not None, "no start-up scan"
        assert cls.odoms.wait_for(lambda m: True, 30) is not None, "no start-up odom"

    # ----- helpers -----

    def step(self, linear=0.0, angular=0.0):
        """One cmd_vel; returns the scan and odom it produced."""
        before = stamp_ns(self.scans.last())
        n_scan, n_odom = self.scans.count(), self.odoms.count()
        t = Twist()
        t.linear.x, t.angular.z = linear, angular
        self.cmd.publish(t)
        scan = self.scans.wait_for(lambda m: stamp_ns(m) == before + PERIOD_NS, 10, n_scan)
        self.assertIsNotNone(scan, "no scan stamped one period after %d ns" % before)
        odom = self.odoms.wait_for(lambda m: stamp_ns(m) == stamp_ns(scan), 10, n_odom)
        self.assertIsNotNone(odom, "no odom with the scan's stamp")
        return scan, odom

    def do_reset(self):
        n_scan, n_odom = self.scans.count(), self.odoms.count()
        self.reset()
        # Lockstep hands out the first observation of the episode at once.
        scan = self.scans.wait_for(lambda m: stamp_ns(m) == 0, 10, n_scan)
        odom = self.odoms.wait_for(lambda m: stamp_ns(m) == 0, 10, n_odom)
        self.assertIsNotNone(scan, "no scan after reset_simulation")
        self.assertIsNotNone(odom, "no odom after reset_simulation")
        return scan, odom

    def teleport(self, x, y, yaw):
        n_odom = self.odoms.count()
        state = self.msg.ModelState()
        state.model_name = "pro_dueling_burger"
        state.pose.position.x, state.pose.position.y = x, y
        state.pose.orientation.z, state.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
        res = self.set_state(state)
        self.assertTrue(res.success, res.status_message)
        odom = self.odoms.wait_for(
            lambda m: abs(m.pose.pose.position.x - x) < 1e-6 and abs(m.pose.pose.position.y - y) < 1e-6, 10, n_odom
        )
        self.assertIsNotNone(odom, "no odom at the teleported pose")
        return odom

    # ----- tests (unittest runs them in name order) -----

    def test_00_gazebo_md5sums(self):
        for name, md5 in GAZEBO_MD5.items():
            cls = getattr(self.msg, name, None) or getattr(self.srv, name)
            self.assertEqual(cls._md5sum, md5, name)

    def test_01_one_command_one_scan(self):
        self.do_reset()
        n = self.scans.count()
        scan, odom = self.step(0.0, 0.0)
        self.assertEqual(stamp_ns(scan), PERIOD_NS)
        time.sleep(1.0)  # nothing else may follow
        self.assertEqual(self.scans.count(), n + 1, "one cmd_vel must give exactly one scan")

    def test_02_hundred_steps_move_three_metres(self):
        self.do_reset()
        for k in range(100):
            scan, odom = self.step(0.15, 0.0)
            self.assertEqual(stamp_ns(scan), (k + 1) * PERIOD_NS)
        x = odom.pose.pose.position.x
        self.assertAlmostEqual(x, 3.0, delta=0.03, msg="100 x 0.2 s at 0.15 m/s")
        self.assertAlmostEqual(odom.pose.pose.position.y, 0.0, delta=1e-6)
        self.assertAlmostEqual(odom.twist.twist.linear.x, 0.15, delta=1e-6)
        state = self.get_state("pro_dueling_burger", "world")
        self.assertTrue(state.success, state.status_message)
        self.assertAlmostEqual(state.pose.position.x, x, delta=1e-6)

    def test_03_reset_returns_to_spawn_and_clears_trajectory(self):
        def trajectory(arr):
            return [m for m in arr.markers if m.ns == "trajectory"]

        # After test_02 the robot has a 3 m trail (published at most 2x/s).
        n = self.markers.count()
        self.step(0.15, 0.0)
        arr = self.markers.wait_for(lambda a: len(trajectory(a)) == 1 and len(trajectory(a)[0].points) > 100, 10, n)
        self.assertIsNotNone(arr, "no trajectory line before the reset")
        line = trajectory(arr)[0]
        self.assertEqual(line.type, line.LINE_STRIP)
        self.assertGreater(line.color.b, line.color.r)
        n = self.markers.count()
        scan, odom = self.do_reset()
        p = odom.pose.pose.position
        self.assertAlmostEqual(p.x, 0.0, delta=1e-9)
        self.assertAlmostEqual(p.y, 0.0, delta=1e-9)
        arr = self.markers.wait_for(lambda a: not trajectory(a), 10, n)
        self.assertIsNotNone(arr, "the trajectory was not cleared by reset_simulation")
        self.assertTrue(any(m.ns == "obstacles" for m in arr.markers), "obstacles vanished on reset")

    def test_04_set_model_state_teleports(self):
        self.do_reset()
        odom = self.teleport(1.0, -1.5, 0.5)
        q = odom.pose.pose.orientation
        self.assertAlmostEqual(2 * math.atan2(q.z, q.w), 0.5, delta=1e-9)
        state = self.get_state("pro_dueling_burger", "")
        self.assertTrue(state.success)
        self.assertAlmostEqual(state.pose.position.x, 1.0, delta=1e-9)
        self.assertAlmostEqual(state.pose.position.y, -1.5, delta=1e-9)
        # A step from there drives along the new heading.
        scan, odom = self.step(0.15, 0.0)
        self.assertGreater(odom.pose.pose.position.x, 1.0)
        self.assertLess(odom.pose.pose.position.y, -1.5 + 0.2)

    def test_05_spawned_obstacle_in_next_scan_and_deleted(self):
        self.do_reset()
        scan, _ = self.step()
        self.assertTrue(math.isinf(front_range(scan)), "the empty world has nothing within 3.5 m ahead")
        req = self.srv.SpawnModelRequest()
        req.model_name = "test_box"
        req.model_xml = BOX_SDF
        req.initial_pose.position.x = 1.0
        req.initial_pose.orientation.w = 1.0
        res = self.spawn(req)
        self.assertTrue(res.success, res.status_message)
        again = self.spawn(req)
        self.assertFalse(again.success, "a second model of the same name must be refused")
        scan, _ = self.step()
        self.assertAlmostEqual(front_range(scan), 0.85, delta=0.05, msg="the box face is 0.85 m ahead")
        state = self.get_state("test_box", "pro_dueling_burger")
        self.assertTrue(state.success, state.status_message)
        self.assertAlmostEqual(state.pose.position.x, 1.0, delta=1e-6)
        res = self.delete("test_box")
        self.assertTrue(res.success, res.status_message)
        scan, _ = self.step()
        self.assertTrue(math.isinf(front_range(scan)), "the deleted box is still seen")

    def test_06_unknown_models_fail_politely(self):
        res = self.delete("no_such_model")
        self.assertFalse(res.success)
        self.assertIn("no_such_model", res.status_message)
        state = self.get_state("no_such_model", "")
        self.assertFalse(state.success)
        self.assertIn("no_such_model", state.status_message)
        s = self.msg.ModelState()
        s.model_name = "no_such_model"
        res = self.set_state(s)
        self.assertFalse(res.success)
        self.assertIn("no_such_model", res.status_message)
        req = self.srv.SpawnModelRequest()
        req.model_name = "broken"
        req.model_xml = "<sdf><model name='x'>"
        res = self.spawn(req)
        self.assertFalse(res.success)
        self.assertTrue(res.status_message)
        # The node is still stepping.
        self.step()

    def test_07_non_finite_command_is_ignored(self):
        self.do_reset()
        self.step(0.1, 0.0)
        scan, odom = self.step(float("nan"), 0.0)
        p = odom.pose.pose.position
        for v in (p.x, p.y, odom.pose.pose.orientation.z, odom.twist.twist.linear.x):
            self.assertTrue(math.isfinite(v), "NaN in odometry")
        self.assertFalse(any(math.isnan(r) for r in scan.ranges), "NaN in the scan")
        self.assertAlmostEqual(odom.twist.twist.linear.x, 0.1, delta=1e-6, msg="the previous command stays")
        scan, odom = self.step(5.0, 0.0)
        self.assertLessEqual(odom.twist.twist.linear.x, 0.22 + 1e-9, "commands beyond the limit are clamped")


if __name__ == "__main__":
    rostest.rosrun("pro_dueling", "lockstep", Lockstep)
