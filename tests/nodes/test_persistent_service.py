#!/usr/bin/python3
"""sim_node's services keep persistent connections, as Gazebo's (roscpp) do.

Runs against `sim.launch mode:=lockstep world:=empty`
(tests/persistent_service.test). rosrust 0.9.12's own service server
answered one request per connection, so a rospy persistent proxy failed on
its second call ("unable to receive data from sender"; issue 11). Checks:
100 calls through one persistent proxy per service on one TCP connection
(set_model_state and get_model_state alternating, each get returning the
pose just set), an idle persistent connection still answers, persistent and
non-persistent proxies side by side, and the rosservice CLI (`type` and
`info` probe the service; `call` makes a request).
"""

import math
import os
import shutil
import subprocess
import time
import unittest

import rospy
import rostest
from std_srvs.srv import Empty

from pd_testlib import gazebo_msgs, package_root

ROBOT = "pro_dueling_burger"


def sockname(proxy):
    """Local address of a persistent proxy's connection (None if none)."""
    t = proxy.transport
    return None if t is None or t.socket is None else t.socket.getsockname()


class PersistentService(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_persistent_service")
        cls.msg, cls.srv = gazebo_msgs()
        # The folder holding the generated gazebo_msgs package (its
        # msg/__init__.py is three levels down), for rosservice.
        cls.gen_dir = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(cls.msg.__file__))))
        for name in ("set_model_state", "get_model_state", "reset_simulation"):
            # rospy's wait_for_service probes the service (probe=1 header).
            rospy.wait_for_service("gazebo/" + name, timeout=60)

    def state(self, x, y, yaw):
        s = self.msg.ModelState()
        s.model_name = ROBOT
        s.pose.position.x, s.pose.position.y = x, y
        s.pose.orientation.z, s.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
        s.reference_frame = "world"
        return s

    def check_pose(self, got, x, y, yaw):
        self.assertTrue(got.success, got.status_message)
        self.assertAlmostEqual(got.pose.position.x, x, delta=1e-9)
        self.assertAlmostEqual(got.pose.position.y, y, delta=1e-9)
        q = got.pose.orientation
        self.assertAlmostEqual(2 * math.atan2(q.z, q.w), yaw, delta=1e-9)

    def test_1_hundred_calls_on_one_persistent_connection(self):
        set_state = rospy.ServiceProxy("gazebo/set_model_state", self.srv.SetModelState, persistent=True)
        get_state = rospy.ServiceProxy("gazebo/get_model_state", self.srv.GetModelState, persistent=True)
        conn = None
        for i in range(100):
            x, y, yaw = 0.02 * i, -0.01 * i, (i % 13) * 0.2 - 1.2
            res = set_state(self.state(x, y, yaw))
            self.assertTrue(res.success, "call %d: %s" % (i, res.status_message))
            got = get_state(ROBOT, "world")
            self.check_pose(got, x, y, yaw)
            now = (sockname(set_state), sockname(get_state))
            self.assertIsNotNone(now[0], "set_model_state proxy has no connection after call %d" % i)
            self.assertIsNotNone(now[1], "get_model_state proxy has no connection after call %d" % i)
            if conn is None:
                conn = now
            # Same local ports: still the first TCP connection of each proxy.
            self.assertEqual(now, conn, "a persistent proxy reconnected at call %d" % i)
        # A model that does not exist is an answer (success false), and the
        # connection goes on.
        got = get_state("no_such_model", "")
        self.assertFalse(got.success)
        self.assertIn("no_such_model", got.status_message)
        # Idle for a while (no server-side idle timeout), then call again.
        time.sleep(3.0)
        self.check_pose(get_state(ROBOT, "world"), 0.02 * 99, -0.01 * 99, (99 % 13) * 0.2 - 1.2)
        self.assertEqual((sockname(set_state), sockname(get_state)), conn)
        set_state.close()
        get_state.close()

    def test_2_persistent_and_plain_proxies_side_by_side(self):
        persistent = rospy.ServiceProxy("gazebo/get_model_state", self.srv.GetModelState, persistent=True)
        plain_set = rospy.ServiceProxy("gazebo/set_model_state", self.srv.SetModelState)
        plain_get = rospy.ServiceProxy("gazebo/get_model_state", self.srv.GetModelState)
        for i in range(10):
            x = 0.1 * i
            self.assertTrue(plain_set(self.state(x, 0.5, 0.0)).success)
            self.check_pose(plain_get(ROBOT, "world"), x, 0.5, 0.0)
            self.check_pose(persistent(ROBOT, "world"), x, 0.5, 0.0)
            self.assertIsNone(plain_get.transport, "a plain proxy keeps no connection")
        # Empty services, both ways.
        Empty_p = rospy.ServiceProxy("gazebo/reset_simulation", Empty, persistent=True)
        Empty_p()
        Empty_p()
        rospy.ServiceProxy("gazebo/reset_simulation", Empty)()
        self.check_pose(persistent(ROBOT, "world"), 0.0, 0.0, 0.0)
        Empty_p.close()
        persistent.close()

    def rosservice(self, *args):
        exe = shutil.which("rosservice")
        if exe is None:
            self.skipTest("rosservice is not installed")
        env = dict(os.environ)
        # rosservice loads a type by finding its package (msg_defs/ holds
        # gazebo_msgs' package.xml; the package walk stops at our own
        # package.xml above it) and importing the generated module.
        env["PYTHONPATH"] = self.gen_dir + (":" + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
        msg_defs = os.path.join(package_root(), "msg_defs")
        env["ROS_PACKAGE_PATH"] = msg_defs + (":" + env["ROS_PACKAGE_PATH"] if env.get("ROS_PACKAGE_PATH") else "")
        r = subprocess.run([exe] + list(args), env=env, capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 0, "rosservice %s: %s%s" % (" ".join(args), r.stdout, r.stderr))
        return r.stdout

    def test_3_rosservice_cli(self):
        name = rospy.resolve_name("gazebo/get_model_state")
        # `type` and `info` probe the service (probe=1): header only.
        self.assertEqual(self.rosservice("type", name).strip(), "gazebo_msgs/GetModelState")
        info = self.rosservice("info", name)
        self.assertIn("Type: gazebo_msgs/GetModelState", info)
        self.assertIn("rosrpc://", info)
        self.assertIn("model_name", info)  # Args: needs the generated class
        out = self.rosservice("call", rospy.resolve_name("gazebo/set_model_state"),
                              "{model_state: {model_name: %s, pose: {position: {x: 0.75, y: 0.25}, "
                              "orientation: {w: 1.0}}, reference_frame: world}}" % ROBOT)
        self.assertIn("success: True", out)
        out = self.rosservice("call", name, "{model_name: %s, relative_entity_name: world}" % ROBOT)
        self.assertIn("success: True", out)
        self.assertIn("x: 0.75", out)
        self.rosservice("call", rospy.resolve_name("gazebo/reset_simulation"))


if __name__ == "__main__":
    rostest.rosrun("pro_dueling", "persistent_service", PersistentService)
