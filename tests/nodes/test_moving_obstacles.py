#!/usr/bin/python3
"""Moving obstacles through sim_node's ROS interface, in lockstep
(tests/moving_obstacles.test, worlds/actor_crossing.world):

- the actor "walker" (a default person cylinder, radius 0.25 m) crosses the
  robot's straight-ahead ray at x = 1.5 m, from y = -2 to y = 2 in 4 s:
  /scan sees it pass (front range 1.25 m at t = 2 s, nothing at t = 0.4 s
  and 3.2 s), and /gazebo/model_states gives its pose and its 1 m/s twist;
- the task obstacle "mover" (tasks_easy.yaml crossing_patrol: 0.5 m/s from
  (3, -1) to (3, 1) and back) moves at that speed and reset_world brings
  it back to its start;
- set_model_state with a twist makes a spawned box drift at that speed in
  simulated time, a zero twist stops it, a NaN twist is refused and changes
  nothing.
"""

import math
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from sensor_msgs.msg import LaserScan
from std_srvs.srv import Empty

from pd_testlib import Inbox, front_range, gazebo_msgs, stamp_ns, wait_until

PERIOD_NS = 200_000_000
BOX_SDF = """<?xml version="1.0"?>
<sdf version="1.6"><model name="box"><static>true</static><link name="link">
<collision name="c"><pose>0 0 0.25 0 0 0</pose><geometry><box><size>0.3 0.3 0.5</size></box></geometry></collision>
</link></model></sdf>
"""


class MovingObstacles(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_moving_obstacles")
        cls.msg, cls.srv = gazebo_msgs()
        cls.scans, cls.states = Inbox(), Inbox()
        rospy.Subscriber("scan", LaserScan, cls.scans, tcp_nodelay=True)
        rospy.Subscriber("gazebo/model_states", cls.msg.ModelStates, cls.states, tcp_nodelay=True)
        cls.cmd = rospy.Publisher("cmd_vel", Twist, queue_size=100)
        for name in ("reset_simulation", "reset_world", "spawn_sdf_model", "set_model_state"):
            rospy.wait_for_service("gazebo/" + name, timeout=60)
        cls.reset = rospy.ServiceProxy("gazebo/reset_simulation", Empty)
        cls.reset_world = rospy.ServiceProxy("gazebo/reset_world", Empty)
        cls.spawn = rospy.ServiceProxy("gazebo/spawn_sdf_model", cls.srv.SpawnModel)
        cls.set_state = rospy.ServiceProxy("gazebo/set_model_state", cls.srv.SetModelState)
        assert wait_until(lambda: cls.cmd.get_num_connections() > 0, 30), "sim_node never subscribed to cmd_vel"
        assert cls.scans.wait_for(lambda m: True, 30) is not None, "no start-up scan"

    def step(self):
        """One zero cmd_vel (the robot stays at the origin); returns the
        step's scan and the model states published after it."""
        before = stamp_ns(self.scans.last())
        n_scan, n_states = self.scans.count(), self.states.count()
        self.cmd.publish(Twist())
        scan = self.scans.wait_for(lambda m: stamp_ns(m) == before + PERIOD_NS, 10, n_scan)
        self.assertIsNotNone(scan, "no scan one period after %d ns" % before)
        states = self.states.wait_for(lambda m: True, 10, n_states)
        self.assertIsNotNone(states, "no model_states after the step")
        return scan, states

    def state_of(self, states, name):
        self.assertIn(name, states.name)
        i = states.name.index(name)
        return states.pose[i], states.twist[i]

    def after(self, call):
        """Calls a reset service and waits for the observation the
        simulator publishes after it (lockstep), so that no message of it is
        still on its way when the next step starts."""
        n_scan, n_states = self.scans.count(), self.states.count()
        call()
        self.assertIsNotNone(self.scans.wait_for(lambda m: True, 10, n_scan), "no scan after the reset")
        self.assertIsNotNone(self.states.wait_for(lambda m: True, 10, n_states), "no model_states after the reset")

    def restart(self):
        self.after(self.reset)
        self.assertEqual(stamp_ns(self.scans.last()), 0)

    def test_1_the_scan_sees_an_actor_pass(self):
        self.restart()
        fronts, walker = {}, {}
        for k in range(1, 17):
            scan, states = self.step()
            fronts[k] = front_range(scan)
            walker[k] = self.state_of(states, "walker")
        # t = 0.4 s: the walker at y = -1.6, off the ray (walls none: inf).
        self.assertTrue(math.isinf(fronts[2]) or fronts[2] > 3.0, fronts[2])
        # t = 2.0 s: on the ray, 1.5 - 0.25 m ahead.
        self.assertAlmostEqual(fronts[10], 1.25, delta=0.02)
        pose, twist = walker[10]
        self.assertAlmostEqual(pose.position.x, 1.5, places=6)
        self.assertAlmostEqual(pose.position.y, 0.0, places=6)
        self.assertAlmostEqual(twist.linear.y, 1.0, places=6)
        # t = 3.2 s: passed (y = 1.2).
        self.assertTrue(math.isinf(fronts[16]) or fronts[16] > 3.0, fronts[16])
        self.assertAlmostEqual(walker[16][0].position.y, 1.2, places=6)

    def test_2_a_task_obstacle_patrols_and_reset_world_restarts_it(self):
        self.restart()
        for _ in range(5):
            _, states = self.step()
        pose, twist = self.state_of(states, "mover")
        self.assertAlmostEqual(pose.position.y, -1.0 + 0.5 * 1.0, places=6)
        self.assertAlmostEqual(twist.linear.y, 0.5, places=6)
        self.after(self.reset_world)
        _, states = self.step()
        pose, _ = self.state_of(states, "mover")
        # reset_world keeps time running but restarts the motion: one step in.
        self.assertAlmostEqual(pose.position.y, -1.0 + 0.5 * 0.2, places=6)

    def test_3_set_model_state_with_a_twist_moves_a_model(self):
        self.restart()
        res = self.spawn("box", BOX_SDF, "", self.msg_pose(0.0, 3.0), "world")
        self.assertTrue(res.success, res.status_message)
        state = self.msg.ModelState()
        state.model_name = "box"
        state.pose = self.msg_pose(0.0, 3.0)
        state.twist.linear.x = 0.5
        res = self.set_state(state)
        self.assertTrue(res.success, res.status_message)
        for _ in range(10):
            _, states = self.step()
        pose, twist = self.state_of(states, "box")
        self.assertAlmostEqual(pose.position.x, 1.0, places=6, msg="0.5 m/s for 2 simulated seconds")
        self.assertAlmostEqual(twist.linear.x, 0.5, places=6)
        # A NaN twist is refused; the box goes on as before.
        bad = self.msg.ModelState()
        bad.model_name = "box"
        bad.pose = self.msg_pose(0.0, 3.0)
        bad.twist.linear.x = float("nan")
        res = self.set_state(bad)
        self.assertFalse(res.success)
        self.assertIn("twist", res.status_message)
        _, states = self.step()
        self.assertAlmostEqual(self.state_of(states, "box")[0].position.x, 1.1, places=6)
        # A zero twist stops it where it is put.
        stop = self.msg.ModelState()
        stop.model_name = "box"
        stop.pose = self.msg_pose(2.0, 3.0)
        self.assertTrue(self.set_state(stop).success)
        for _ in range(3):
            _, states = self.step()
        pose, twist = self.state_of(states, "box")
        self.assertAlmostEqual(pose.position.x, 2.0, places=6)
        self.assertEqual(twist.linear.x, 0.0)

    def msg_pose(self, x, y):
        from geometry_msgs.msg import Pose

        p = Pose()
        p.position.x, p.position.y = x, y
        p.orientation.w = 1.0
        return p


if __name__ == "__main__":
    rostest.rosrun("pro_dueling", "moving_obstacles", MovingObstacles)
