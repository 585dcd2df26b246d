#!/usr/bin/python3
"""The gymnasium environment (python/pro_dueling/gym.py) against two
simulators in lockstep, side by side in namespaces (tests/gym.test): env0
runs the discrete world with task "discrete", env1 the empty world with
random tasks. Checks resets (the robot at the task's start, the goal model at
the goal, seeded random tasks), namespaces (stepping one leaves the other
alone), episode ends (terminated on goal and collision with the paper's
reward, truncated at max_steps, nothing after the end), random-action
episodes with finite observations of the declared shape, and the raw-scan
observation. gymnasium missing is a failure, not a skip (scripts/setup.sh
installs it).
"""

import math
import os
import sys
import time
import unittest

import numpy as np
import rospy
import rostest

from pd_testlib import gazebo_msgs, package_root

ROOT = package_root()
# What scripts/env.sh puts on PYTHONPATH: the package's Python folder and the
# gymnasium that scripts/setup.sh installs.
for _p in (os.path.join(ROOT, "python"), os.path.join(ROOT, "target", "python-deps")):
    if os.path.isdir(_p) and _p not in sys.path:
        sys.path.insert(0, _p)

MAX_STEPS = 25
PERIOD = 0.2


class Gym(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_gym")
        cls.msg, cls.srv = gazebo_msgs()  # before pro_dueling.gym imports gazebo_msgs
        try:
            import gymnasium  # noqa: F401
        except ImportError as e:
            raise AssertionError("gymnasium is not installed (bash scripts/setup.sh installs it): %s" % e)
        from pro_dueling import gym as pd_gym

        cls.pd_gym = pd_gym
        for ns in ("env0", "env1"):
            rospy.wait_for_service("/%s/gazebo/set_model_state" % ns, timeout=60)
        cls.env0 = pd_gym.ProDuelingEnv(task="discrete", namespace="env0", max_steps=MAX_STEPS)
        cls.env1 = pd_gym.ProDuelingEnv(
            task="random", namespace="/env1/", max_steps=MAX_STEPS, random_area=(-3.0, 3.0, -3.0, 3.0)
        )
        cls.get_state = {
            ns: rospy.ServiceProxy("/%s/gazebo/get_model_state" % ns, cls.srv.GetModelState) for ns in ("env0", "env1")
        }

    def check_obs(self, env, obs):
        self.assertIsInstance(obs, np.ndarray)
        self.assertEqual(obs.dtype, np.float32)
        self.assertEqual(obs.shape, env.observation_space.shape)
        self.assertTrue(np.all(np.isfinite(obs)), obs)
        self.assertTrue(env.observation_space.contains(obs))

    def check_step(self, env, obs, reward, terminated, truncated, info, steps):
        """The step is consistent with the paper's reward and the step limit."""
        self.check_obs(env, obs)
        cfg = env.config["reward"]
        raw = info["raw_state"]
        d_g, theta = float(raw[-2]), float(raw[-1])
        collision = info["min_range"] < cfg["collision_distance"]
        goal = not collision and d_g < cfg["goal_distance"]
        r_theta = cfg["heading"] if abs(theta) < math.pi / 2 else -cfg["heading"]
        self.assertFalse(terminated and truncated)
        if collision:
            self.assertEqual(info["outcome"], "collision")
            self.assertAlmostEqual(reward, r_theta + cfg["collision"], places=6)
        elif goal:
            self.assertEqual(info["outcome"], "goal")
            self.assertAlmostEqual(reward, r_theta + cfg["goal"], places=6)
        else:
            self.assertAlmostEqual(reward, r_theta, places=6)
        self.assertEqual(terminated, collision or goal)
        self.assertEqual(truncated, not terminated and steps == MAX_STEPS)
        if truncated:
            self.assertEqual(info["outcome"], "timeout")
        self.assertLessEqual(steps, MAX_STEPS)
        self.assertEqual(info["steps"], steps)

    def run_episode(self, env, reset_kwargs, policy, seed=0):
        obs, info = env.reset(**reset_kwargs)
        self.check_obs(env, obs)
        rng = np.random.default_rng(seed)
        t = info["time"]
        steps = 0
        while True:
            a = policy(rng)
            obs, reward, terminated, truncated, info = env.step(a)
            steps += 1
            self.check_step(env, obs, reward, terminated, truncated, info, steps)
            # Lockstep: one command, one period, scan and odometry paired.
            self.assertAlmostEqual(info["time"], t + PERIOD, places=6)
            t = info["time"]
            if terminated or truncated:
                break
        with self.assertRaises(RuntimeError):
            env.step(2)
        return steps, info, terminated, truncated

    def test_00_spaces(self):
        for env in (self.env0, self.env1):
            self.assertEqual(env.action_space.n, 5)
            self.assertEqual(env.observation_space.shape, (14,))
        self.assertEqual(self.env0.actions["angular_speeds"], [-1.5, -0.75, 0.0, 0.75, 1.5])

    def test_01_reset_puts_the_robot_at_the_task_start(self):
        tasks = self.pd_gym.load_tasks()
        start, goal = tasks["discrete"]["start"], tasks["discrete"]["goal"]
        for seed in (1, 2):
            # Drive away first, so the reset has to move the robot.
            self.env0.reset(seed=seed)
            for _ in range(5):
                self.env0.step(4)
            obs, info = self.env0.reset()
            self.check_obs(self.env0, obs)
            x, y, yaw = info["pose"]
            self.assertAlmostEqual(x, start[0], delta=1e-6)
            self.assertAlmostEqual(y, start[1], delta=1e-6)
            self.assertAlmostEqual(yaw, start[2], delta=1e-6)
            s = self.get_state["env0"]("pro_dueling_burger", "world")
            self.assertTrue(s.success, s.status_message)
            self.assertAlmostEqual(s.pose.position.x, start[0], delta=1e-6)
            self.assertAlmostEqual(s.pose.position.y, start[1], delta=1e-6)
            g = self.get_state["env0"]("goal", "world")
            self.assertTrue(g.success, "no goal model: %s" % g.status_message)
            self.assertAlmostEqual(g.pose.position.x, goal[0], delta=1e-6)
            self.assertAlmostEqual(g.pose.position.y, goal[1], delta=1e-6)
            # The observation is the state of that pose: D_g and theta_g.
            d = math.hypot(goal[0] - start[0], goal[1] - start[1])
            self.assertAlmostEqual(float(info["raw_state"][12]), d, places=5)
            self.assertAlmostEqual(float(obs[12]), d / 5.0, places=5)

    def test_02_random_tasks_are_seeded(self):
        _, a = self.env1.reset(seed=7)
        _, b = self.env1.reset(seed=7)
        _, c = self.env1.reset(seed=8)
        self.assertEqual(a["start"], b["start"])
        self.assertEqual(a["goal"], b["goal"])
        self.assertNotEqual(a["start"], c["start"])
        for info in (a, b, c):
            sx, sy, _ = info["start"]
            gx, gy = info["goal"]
            for v in (sx, sy, gx, gy):
                self.assertTrue(-3.0 + 0.4 <= v <= 3.0 - 0.4, info)
            self.assertTrue(1.0 <= math.hypot(gx - sx, gy - sy) <= 7.0, info)
        x, y, yaw = c["pose"]
        self.assertAlmostEqual(x, c["start"][0], delta=1e-6)
        self.assertAlmostEqual(y, c["start"][1], delta=1e-6)
        s = self.get_state["env1"]("pro_dueling_burger", "world")
        self.assertAlmostEqual(s.pose.position.x, c["start"][0], delta=1e-6)

    def test_03_namespaces_side_by_side(self):
        self.env0.reset()
        self.env1.reset(seed=3)
        n1 = self.env1._scans.count
        t0 = None
        for _ in range(5):
            _, _, term, trunc, info = self.env0.step(2)
            t0 = info["time"]
            if term or trunc:
                break
        time.sleep(0.5)  # wall time: rospy's clock is /clock, which no one publishes here
        self.assertEqual(self.env1._scans.count, n1, "env1 stepped with env0")
        _, _, _, _, info1 = self.env1.step(2)
        self.assertNotEqual(info1["pose"][:2], (-2.5, -2.5))
        self.assertGreater(t0, 0.0)
        # Each env sees its own robot: env0 near the discrete start, env1 at
        # its random start.
        s0 = self.get_state["env0"]("pro_dueling_burger", "world")
        self.assertLess(math.hypot(s0.pose.position.x + 2.5, s0.pose.position.y + 2.5), 0.2)

    def test_04_goal_terminates(self):
        steps, info, terminated, truncated = self.run_episode(
            self.env1, {"options": {"start": (0.0, 0.0, 0.0), "goal": (0.5, 0.0)}}, lambda rng: 2
        )
        self.assertTrue(terminated)
        self.assertFalse(truncated)
        self.assertEqual(info["outcome"], "goal")
        # (0.5 - 0.2) m at 0.15 m/s and 0.2 s per step: about 10 steps.
        self.assertTrue(9 <= steps <= 12, steps)

    def test_05_collision_terminates(self):
        # The discrete world's east wall's inner face is at x = 3.5.
        steps, info, terminated, truncated = self.run_episode(
            self.env0, {"options": {"start": (3.0, 0.0, 0.0), "goal": (0.0, 0.0)}}, lambda rng: 2
        )
        self.assertTrue(terminated)
        self.assertEqual(info["outcome"], "collision")
        self.assertLess(steps, 15)

    def test_06_truncated_at_max_steps(self):
        # Circling in the empty world never reaches a goal 2.5 m away.
        steps, info, terminated, truncated = self.run_episode(
            self.env1, {"options": {"start": (0.0, 0.0, 0.0), "goal": (2.5, 0.0)}}, lambda rng: 0
        )
        self.assertTrue(truncated)
        self.assertFalse(terminated)
        self.assertEqual(steps, MAX_STEPS)
        self.assertEqual(info["outcome"], "timeout")

    def test_07_random_action_episodes(self):
        ends = {"goal": 0, "collision": 0, "timeout": 0}
        for k in range(6):
            # env0: its task, then random tasks in the area of the discrete
            # world's obstacle markers; env1: random tasks.
            env0_kwargs = {"seed": k} if k % 2 == 0 else {"seed": k, "options": {"task": "random"}}
            for env, kwargs in ((self.env0, env0_kwargs), (self.env1, {"seed": 100 + k})):
                steps, info, _, _ = self.run_episode(
                    env, kwargs, lambda rng: int(rng.integers(5)), seed=k
                )
                ends[info["outcome"]] += 1
        self.assertEqual(sum(ends.values()), 12)
        # The discrete world's outer walls: outer faces at +-3.6 m.
        for got, want in zip(self.env0.random_area, (-3.6, 3.6, -3.6, 3.6)):
            self.assertAlmostEqual(got, want, delta=1e-6)
        print("random-action episodes: %s" % ends)

    def test_08_raw_scan_observation(self):
        env = self.pd_gym.ProDuelingEnv(task="random", namespace="env1", observation="raw", random_area=(-3, 3, -3, 3))
        try:
            obs, info = env.reset(seed=1)
            self.assertEqual(obs.shape, (61 + 2,))
            self.assertEqual(env.observation_space.shape, (63,))
            self.assertFalse(np.any(np.isnan(obs)))
            self.assertAlmostEqual(float(obs[-2]), float(info["raw_state"][12]), places=6)
            obs, *_ = env.step(2)
            self.assertEqual(obs.shape, (63,))
        finally:
            env.close()


if __name__ == "__main__":
    rostest.rosrun("pro_dueling", "gym", Gym)
