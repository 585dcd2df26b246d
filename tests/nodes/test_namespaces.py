#!/usr/bin/python3
"""Two simulators side by side in namespaces env0 and env1 on one master:
each has its own topics, services, tf and clock, and stepping one leaves the
other alone."""

import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan
from std_srvs.srv import Empty
from tf2_msgs.msg import TFMessage

from pd_testlib import Inbox, settle, stamp_ns, wait_until


class Namespaces(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_namespaces")
        cls.scans = {ns: Inbox() for ns in ("env0", "env1")}
        cls.clocks = {ns: Inbox() for ns in ("env0", "env1")}
        cls.tfs = {ns: Inbox() for ns in ("env0", "env1")}
        cls.cmd = {}
        for ns in ("env0", "env1"):
            rospy.Subscriber("/%s/scan" % ns, LaserScan, cls.scans[ns])
            rospy.Subscriber("/%s/clock" % ns, Clock, cls.clocks[ns])
            rospy.Subscriber("/%s/tf" % ns, TFMessage, cls.tfs[ns])
            cls.cmd[ns] = rospy.Publisher("/%s/cmd_vel" % ns, Twist, queue_size=10)
            rospy.wait_for_service("/%s/gazebo/reset_simulation" % ns, timeout=60)
        for ns in ("env0", "env1"):
            assert wait_until(lambda: cls.cmd[ns].get_num_connections() > 0, 30)
            assert cls.scans[ns].wait_for(lambda m: True, 30) is not None

    def test_stepping_one_leaves_the_other(self):
        # Messages from start-up or from the other test's reset of env1 may
        # still be in flight (scan, odom and clock travel on separate
        # connections); count only once env1 has been quiet for a while.
        settle([self.scans["env1"], self.clocks["env1"]])
        n1, c1 = self.scans["env1"].count(), self.clocks["env1"].count()
        for k in range(3):
            n0 = self.scans["env0"].count()
            self.cmd["env0"].publish(Twist())
            self.assertIsNotNone(self.scans["env0"].wait_for(lambda m: stamp_ns(m) == (k + 1) * 200_000_000, 10, n0))
        time.sleep(0.5)
        self.assertEqual(self.scans["env1"].count(), n1, "env1 stepped with env0")
        self.assertGreater(self.clocks["env0"].count(), 0)
        self.assertEqual(self.clocks["env1"].count(), c1, "env1's clock moved")
        self.assertEqual(stamp_ns(self.tfs["env0"].last().transforms[0]), 3 * 200_000_000)

    def test_no_global_clock_or_tf(self):
        topics = dict(rospy.get_published_topics())
        self.assertNotIn("/clock", topics)
        self.assertNotIn("/tf", topics)
        self.assertIn("/env0/clock", topics)
        self.assertIn("/env1/tf_static", topics)
        n = self.scans["env1"].count()
        rospy.ServiceProxy("/env1/gazebo/reset_simulation", Empty)()
        # A reset in lockstep hands out a fresh observation, on env1 only.
        self.assertIsNotNone(self.scans["env1"].wait_for(lambda m: stamp_ns(m) == 0, 10, n))


if __name__ == "__main__":
    rostest.rosrun("pro_dueling", "namespaces", Namespaces)
