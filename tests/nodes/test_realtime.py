#!/usr/bin/python3
"""Realtime mode: scan at the laser's update_rate (5 Hz) and odom at the
diff-drive plugin's updateRate (30 Hz), both in simulated time (stamps) and,
at real_time_factor 1, in wall time; /clock keeps pace with the wall."""

import time
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan

from pd_testlib import Inbox, stamp_ns

SCAN_HZ, ODOM_HZ = 5.0, 30.0  # urdf/pro_dueling_burger.urdf
WINDOW_S = 6.0


class Realtime(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_realtime")
        cls.scans, cls.odoms, cls.clocks = Inbox(), Inbox(), Inbox()
        cls.wall = {}

        def timed(inbox, key):
            def cb(msg):
                cls.wall.setdefault(key, []).append(time.monotonic())
                inbox(msg)

            return cb

        rospy.Subscriber("scan", LaserScan, timed(cls.scans, "scan"))
        rospy.Subscriber("odom", Odometry, timed(cls.odoms, "odom"))
        rospy.Subscriber("clock", Clock, timed(cls.clocks, "clock"))
        assert cls.scans.wait_for(lambda m: True, 60) is not None, "no scan at all"
        time.sleep(WINDOW_S)

    def rates(self, inbox, key):
        msgs = inbox.messages[1:]  # the first may predate our connection's start
        wall = self.wall[key][1:]
        self.assertGreater(len(msgs), 5)
        sim = (len(msgs) - 1) / ((stamp_ns(msgs[-1]) - stamp_ns(msgs[0])) * 1e-9)
        real = (len(wall) - 1) / (wall[-1] - wall[0])
        return sim, real

    def test_scan_rate(self):
        sim, real = self.rates(self.scans, "scan")
        self.assertAlmostEqual(sim, SCAN_HZ, delta=0.02 * SCAN_HZ)
        self.assertAlmostEqual(real, SCAN_HZ, delta=0.10 * SCAN_HZ)

    def test_odom_rate(self):
        sim, real = self.rates(self.odoms, "odom")
        self.assertAlmostEqual(sim, ODOM_HZ, delta=0.02 * ODOM_HZ)
        self.assertAlmostEqual(real, ODOM_HZ, delta=0.10 * ODOM_HZ)

    def test_clock_follows_the_wall(self):
        c = self.clocks.messages
        w = self.wall["clock"]
        sim_s = (c[-1].clock.to_nsec() - c[1].clock.to_nsec()) * 1e-9
        wall_s = w[-1] - w[1]
        self.assertAlmostEqual(sim_s / wall_s, 1.0, delta=0.05)
        self.assertTrue(all(a.clock <= b.clock for a, b in zip(c, c[1:])), "the clock went backwards")


if __name__ == "__main__":
    rostest.rosrun("pro_dueling", "realtime", Realtime)
