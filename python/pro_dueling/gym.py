"""A gymnasium environment over the simulator's ROS interface.

    from pro_dueling.gym import ProDuelingEnv
    env = ProDuelingEnv(task="mixed1", namespace="env0", mode="lockstep")
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

It talks to a running `sim_node` (`roslaunch pro_dueling sim.launch
mode:=lockstep world:=mixed1 ns:=env0`) as the Rust trainer's client does (`src/ros/env_client.rs`): `cmd_vel`, `scan`, `odom`
and `gazebo/set_model_state` / `gazebo/spawn_sdf_model`, all under
`namespace`. Observations and rewards are the Rust learner's
(`pro_dueling.state`, checked against the Rust code by
`tests/state_parity.py`), read from `config/agent.yaml` or the file given.

Needs rospy (Debian's /usr/bin/python3), numpy, gymnasium and the generated
gazebo_msgs module (`source scripts/env.sh` puts the last two on
PYTHONPATH after `bash scripts/setup.sh`).
"""

import math
import os
import sys
import threading
import time

try:
    import gymnasium
    from gymnasium import spaces
except ImportError as _e:  # pragma: no cover - depends on the installation
    raise ImportError(
        "pro_dueling.gym needs gymnasium, which is not installed for %s (%s). "
        "`bash scripts/setup.sh` installs it into target/python-deps and `source scripts/env.sh` "
        "puts that on PYTHONPATH; elsewhere: pip install gymnasium" % (sys.executable, _e)
    ) from _e

import numpy as np

try:
    import rospy
    from geometry_msgs.msg import Pose, Twist
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import LaserScan
    from std_srvs.srv import Empty
    from visualization_msgs.msg import Marker, MarkerArray
except ImportError as _e:  # pragma: no cover
    raise ImportError(
        "pro_dueling.gym needs rospy and the ROS message modules (%s): run it with Debian's "
        "/usr/bin/python3, not a pyenv or conda python" % _e
    ) from _e

try:
    from gazebo_msgs.msg import ModelState
    from gazebo_msgs.srv import SetModelState, SpawnModel, SpawnModelRequest
except ImportError as _e:  # pragma: no cover
    raise ImportError(
        "pro_dueling.gym needs the gazebo_msgs Python module (%s): `bash scripts/setup.sh` generates it "
        "into target/python and `source scripts/env.sh` puts that on PYTHONPATH" % _e
    ) from _e

from . import state as _state

__all__ = ["ProDuelingEnv", "load_tasks", "MODES", "OBSERVATIONS"]

MODES = ("lockstep", "realtime", "fast")
OBSERVATIONS = ("state", "raw_state", "raw")

# The goal model the Rust client spawns when the simulator has none: a grey
# 0.2 m box the laser does not see (no collision).
GOAL_SDF = (
    "<sdf version='1.6'><model name='{name}'><static>true</static><link name='link'>"
    "<visual name='visual'><geometry><box><size>0.2 0.2 0.2</size></box></geometry>"
    "<material><ambient>0.5 0.5 0.5 1</ambient><diffuse>0.5 0.5 0.5 1</diffuse></material>"
    "</visual></link></model></sdf>"
)


def load_tasks(path=None):
    """The tasks of config/tasks.yaml (or `path`) by name: {name: {"start":
    (x, y, yaw), "goal": (x, y), "world": file, "dynamic": bool}}; dynamic
    tasks have moving obstacles (run the simulator with `task:=NAME`)."""
    import yaml

    if path is None:
        path = os.path.join(_state.package_root(), "config", "tasks.yaml")
    with open(path) as f:
        doc = yaml.safe_load(f) or {}
    tasks = {}
    for t in doc.get("tasks") or []:
        start = [float(v) for v in t["start"]]
        if len(start) == 2:
            start.append(0.0)
        tasks[t["name"]] = {
            "start": tuple(start[:3]),
            "goal": (float(t["goal"][0]), float(t["goal"][1])),
            "world": t.get("world", ""),
            "dynamic": any("motion" in o for o in t.get("obstacles") or []),
        }
    return tasks


def _stamp(msg):
    return msg.header.stamp.secs + msg.header.stamp.nsecs * 1e-9


def _yaw(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def _near(a, b, tol):
    dyaw = _state.wrap_angle(a[2] - b[2])
    return abs(a[0] - b[0]) <= tol and abs(a[1] - b[1]) <= tol and abs(dyaw) <= tol


class _Inbox:
    """The messages of one topic with a running count, for waiting on."""

    def __init__(self, keep=64):
        self.keep = keep
        self.count = 0
        self.items = []  # (index, message), the newest `keep`
        self.cv = threading.Condition()

    def __call__(self, msg):
        with self.cv:
            self.items.append((self.count, msg))
            self.count += 1
            if len(self.items) > self.keep:
                del self.items[: len(self.items) - self.keep]
            self.cv.notify_all()

    def since(self, index):
        """Messages with index >= `index` (call with cv held)."""
        return [(i, m) for i, m in self.items if i >= index]

    def last(self):
        with self.cv:
            return self.items[-1][1] if self.items else None


# One subscription per topic and process, shared by the environments on it:
# rospy joins a second Subscriber of a topic to the first one's connection,
# and the latched message that came before it is not delivered again.
_SHARED = {}
_SHARED_LOCK = threading.Lock()


def _subscribe(name, msg_type, keep):
    """The inbox of topic `name`, subscribed once per process."""
    with _SHARED_LOCK:
        entry = _SHARED.get(name)
        if entry is None:
            inbox = _Inbox(keep)
            sub = rospy.Subscriber(name, msg_type, inbox, queue_size=100, tcp_nodelay=True)
            entry = _SHARED[name] = [inbox, sub, 0]
        entry[2] += 1
        return entry[0]


def _unsubscribe(name):
    with _SHARED_LOCK:
        entry = _SHARED.get(name)
        if entry is not None:
            entry[2] -= 1
            if entry[2] <= 0:
                entry[1].unregister()
                del _SHARED[name]


class ProDuelingEnv(gymnasium.Env):
    """The paper's navigation task over ROS as a gymnasium environment.

    Arguments:
      task: a task name of config/tasks.yaml (start and goal from there;
        the simulator must run that task's world), or "random": a new start
        and goal every reset, drawn with `self.np_random` (see `reset`).
      namespace: the simulator instance's namespace (`sim.launch ns:=...`);
        "" = this node's own namespace.
      mode: "lockstep" (each step publishes one cmd_vel and waits for the
        scan and odometry of that step, paired by stamp), "realtime" or
        "fast" (publish the command, wait for the next scan, pair it with the
        odometry nearest in time). Must match the simulator's `~mode`. In
        fast mode the simulator does not wait, so a step lasts as long as
        the client takes: learn in lockstep.
      observation: "state" (default: the network input of the Rust trainer,
        normalised as `state.normalize` says), "raw_state" (the paper's
        vector: sector minima in m, D_g in m, theta_g in rad) or "raw" (the
        scan's ranges as published, +-inf included, followed by D_g and
        theta_g).
      config: the learner configuration (default config/agent.yaml): its
        state, reward, actions and trainer.max_steps.
      max_steps: steps until an episode is truncated (default the config's
        trainer.max_steps, 400).
      reward_scale: rewards are in the paper's units (Eq. 5, what the Rust
        reward and episodes.csv give) times this (default 1; the Rust trainer
        learns from reward.scale = 0.005 times them).
      random_area: (xmin, xmax, ymin, ymax) in m for task="random" (default:
        the bounding box of the simulator's obstacle markers).
      clearance, distance: random tasks keep `clearance` m free around start
        and goal (laser, looking both ways) and put them `distance` = (min,
        max) m apart (defaults 0.4 and (1, 7), as `pd_train_sim --random-tasks`).
      tasks_file: the task list (default config/tasks.yaml).
      robot_model, goal_model: model names in the simulator.
      timeout: seconds to wait for the simulator before TimeoutError.

    info (reset and step): "raw_state", "pose" (x, y, yaw), "goal", "time"
    (simulated s), "min_range", "steps", "outcome" ("goal", "collision",
    "timeout" or None), "start".
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        task="mixed1",
        namespace="",
        mode="lockstep",
        observation="state",
        config=None,
        max_steps=None,
        reward_scale=1.0,
        random_area=None,
        clearance=0.4,
        distance=(1.0, 7.0),
        tasks_file=None,
        robot_model="pro_dueling_burger",
        goal_model="goal",
        timeout=30.0,
        reset_tolerance=0.01,
        node_name="pro_dueling_gym",
    ):
        super().__init__()
        if mode not in MODES:
            raise ValueError("mode %r: not one of %s" % (mode, ", ".join(MODES)))
        if observation not in OBSERVATIONS:
            raise ValueError("observation %r: not one of %s" % (observation, ", ".join(OBSERVATIONS)))
        self.mode = mode
        self.lockstep = mode == "lockstep"
        self.observation = observation
        self.config = _state.load_config(config)
        self.builder = _state.StateBuilder(self.config["state"])
        self.reward_fn = _state.Reward(self.config["reward"], self.config["reward_kind"])
        self.actions = self.config["actions"]
        self.max_steps = int(max_steps if max_steps is not None else self.config["max_steps"])
        if self.max_steps <= 0:
            raise ValueError("max_steps = %r: must be > 0" % self.max_steps)
        self.reward_scale = float(reward_scale)
        self.tasks = load_tasks(tasks_file)
        self.task_name = task
        if task != "random" and task not in self.tasks:
            raise ValueError("task %r: not in %s (%s) nor 'random'" % (task, tasks_file or "config/tasks.yaml", ", ".join(self.tasks)))
        self.random_area = tuple(float(v) for v in random_area) if random_area is not None else None
        self.clearance = float(clearance)
        self.distance = (float(distance[0]), float(distance[1]))
        self.robot_model = robot_model
        self.goal_model = goal_model
        self.timeout = float(timeout)
        self.reset_tolerance = float(reset_tolerance)
        ns = namespace.strip("/")
        self.namespace = ns
        self._prefix = "/" + ns + "/" if ns else ""

        if not rospy.core.is_initialized():
            rospy.init_node(node_name, anonymous=True, disable_signals=True)
        self._topics = [self._name("scan"), self._name("odom")]
        self._scans = _subscribe(self._topics[0], LaserScan, 64)
        self._odoms = _subscribe(self._topics[1], Odometry, 256)
        self._cmd = rospy.Publisher(self._name("cmd_vel"), Twist, queue_size=100, tcp_nodelay=True)
        self._set_state = rospy.ServiceProxy(self._name("gazebo/set_model_state"), SetModelState)
        self._spawn = rospy.ServiceProxy(self._name("gazebo/spawn_sdf_model"), SpawnModel)
        self._reset_world = rospy.ServiceProxy(self._name("gazebo/reset_world"), Empty)
        self._start = None
        self._goal = None
        self._steps = 0
        self._done = True
        self._check_world()

        # The scan's size fixes the observation space: wait for the first
        # one (latched in lockstep; the next laser period otherwise).
        scan = self._wait_msg(self._scans, 0, lambda m: True, "the first scan on " + self._name("scan"))
        self._wait_msg(self._odoms, 0, lambda m: True, "the first odometry on " + self._name("odom"))
        self.n_rays = len(scan.ranges)
        self.action_space = spaces.Discrete(len(self.actions["angular_speeds"]))
        # Bounds: sector ranges in [0, range_max] (or [0, 1] normalised),
        # D_g >= 0, theta_g in [-pi, pi] (or [-1, 1]); the raw scan has +-inf.
        sectors = self.config["state"]["sectors"]
        norm = self.config["state"]["normalize"] and observation == "state"
        if observation == "raw":
            low = np.concatenate([np.full(self.n_rays, -np.inf), [0.0, -math.pi]])
            high = np.concatenate([np.full(self.n_rays, np.inf), [np.inf, math.pi]])
        else:
            top = 1.0 if norm else float(scan.range_max)
            low = np.array([0.0] * sectors + [0.0, -1.0 if norm else -math.pi])
            high = np.array([top] * sectors + [np.inf, 1.0 if norm else math.pi])
        self.observation_space = spaces.Box(low.astype(np.float32), high.astype(np.float32), dtype=np.float32)

    # ----- ROS plumbing -----

    def _name(self, rel):
        return self._prefix + rel

    def _check_world(self):
        """Warns when the simulator runs another world than the task's."""
        if self.task_name == "random":
            return
        want = os.path.splitext(os.path.basename(self.tasks[self.task_name]["world"]))[0]
        try:
            have = rospy.get_param(self._name("sim_node/world"))
        except (KeyError, rospy.ROSException, OSError):
            return
        have = os.path.splitext(os.path.basename(str(have)))[0]
        if want and have and want != have:
            rospy.logwarn(
                "pro_dueling.gym: task %s is in world %s, but %s runs world %s",
                self.task_name,
                want,
                self._name("sim_node"),
                have,
            )

    def _wait_msg(self, inbox, index, pred, what):
        """First message of `inbox` with index >= `index` accepted by
        `pred`; TimeoutError after `self.timeout` s."""
        end = time.monotonic() + self.timeout
        with inbox.cv:
            while True:
                for _, m in inbox.since(index):
                    if pred(m):
                        return m
                left = end - time.monotonic()
                if left <= 0:
                    raise TimeoutError(
                        "pro_dueling.gym: no %s within %.0f s (is sim_node running in %s mode%s, unpaused?)"
                        % (what, self.timeout, self.mode, " in namespace /" + self.namespace if self.namespace else "")
                    )
                if rospy.is_shutdown():
                    raise RuntimeError("pro_dueling.gym: ROS is shutting down")
                inbox.cv.wait(min(left, 0.1))

    def _wait_for_command_subscriber(self):
        # A command published before the simulator's connection is up is
        # lost, and in lockstep a lost command is a step that never happens.
        end = time.monotonic() + self.timeout
        while self._cmd.get_num_connections() == 0:
            if time.monotonic() > end:
                raise TimeoutError("pro_dueling.gym: nobody subscribes to %s (is sim_node running?)" % self._name("cmd_vel"))
            time.sleep(0.01)

    def _send(self, linear, angular):
        t = Twist()
        t.linear.x, t.angular.z = float(linear), float(angular)
        self._cmd.publish(t)

    def _set_model_state(self, model, x, y, yaw, z=0.0):
        s = ModelState()
        s.model_name = model
        s.pose.position.x, s.pose.position.y, s.pose.position.z = float(x), float(y), float(z)
        s.pose.orientation.z, s.pose.orientation.w = math.sin(yaw / 2.0), math.cos(yaw / 2.0)
        s.reference_frame = "world"
        rospy.wait_for_service(self._name("gazebo/set_model_state"), timeout=self.timeout)
        return self._set_state(s).success

    def _place_goal(self, goal):
        # Every reset (one service call): a restarted simulator has lost the
        # goal model, which is then spawned again.
        if not self._set_model_state(self.goal_model, goal[0], goal[1], 0.0, z=0.1):
            req = SpawnModelRequest()
            req.model_name = self.goal_model
            req.model_xml = GOAL_SDF.format(name=self.goal_model)
            req.initial_pose.position.x, req.initial_pose.position.y = goal
            req.initial_pose.position.z = 0.1
            req.initial_pose.orientation.w = 1.0
            req.reference_frame = "world"
            rospy.wait_for_service(self._name("gazebo/spawn_sdf_model"), timeout=self.timeout)
            res = self._spawn(req)
            if not res.success:
                raise RuntimeError("pro_dueling.gym: cannot spawn the goal model %r: %s" % (self.goal_model, res.status_message))

    def _odom_pose(self, m):
        p = m.pose.pose
        return (p.position.x, p.position.y, _yaw(p.orientation))

    def _teleport(self, pose):
        """Puts the robot at `pose` and returns the first observation there
        (scan, odom). A lockstep teleport publishes one scan and one
        odometry without advancing time, so they carry the stamp of the
        observation before: as the Rust client, count messages and check the
        odometry's pose instead of waiting for a new stamp."""
        with self._scans.cv:
            n_scan = self._scans.count
        with self._odoms.cv:
            n_odom = self._odoms.count
        if not self._set_model_state(self.robot_model, *pose):
            raise RuntimeError(
                "pro_dueling.gym: set_model_state: the simulator has no model %r (robot_model=...)" % self.robot_model
            )
        tol = self.reset_tolerance
        odom = self._wait_msg(
            self._odoms, n_odom, lambda m: _near(self._odom_pose(m), pose, tol), "odometry at the teleported pose"
        )
        if self.lockstep:
            # Exactly one scan per teleport: the first one counted after it.
            scan = self._wait_msg(self._scans, n_scan, lambda m: True, "the scan after the teleport")
        else:
            # The next scan taken at or after the odometry at the new pose.
            t = _stamp(odom)
            scan = self._wait_msg(self._scans, n_scan, lambda m: _stamp(m) >= t, "the scan after the teleport")
            odom = self._odom_near(_stamp(scan))
        return scan, odom

    def _odom_near(self, t):
        """Realtime and fast: the odometry nearest in time to a scan stamped
        `t`, once one at least as new has come (the odometry runs at its own
        rate, on its own connection)."""
        self._wait_msg(self._odoms, 0, lambda m: _stamp(m) >= t - 1e-9, "odometry as new as the scan")
        with self._odoms.cv:
            return min((m for _, m in self._odoms.items), key=lambda m: abs(_stamp(m) - t))

    def _observe(self, scan, odom):
        pose = self._odom_pose(odom)
        raw, inp, f = self.builder.build(
            scan.ranges, scan.angle_min, scan.angle_increment, scan.range_max, pose, self._goal
        )
        if self.observation == "state":
            obs = inp
        elif self.observation == "raw_state":
            obs = raw.copy()
        else:
            obs = np.concatenate([np.asarray(scan.ranges, dtype=np.float32), raw[-2:]])
        info = {
            "raw_state": raw,
            "pose": pose,
            "goal": self._goal,
            "start": self._start,
            "time": _stamp(scan),
            "min_range": f.min_range,
            "steps": self._steps,
            "outcome": None,
        }
        return obs, f, info

    # ----- random tasks -----

    def _area(self):
        if self.random_area is not None:
            return self.random_area
        name = self._name("visualization_marker_array")
        markers = _subscribe(name, MarkerArray, 2)
        try:
            arr = self._wait_msg(markers, 0, lambda m: True, "the obstacle markers on %s (or give random_area)" % name)
        finally:
            _unsubscribe(name)
        lo, hi = [math.inf, math.inf], [-math.inf, -math.inf]
        for m in arr.markers:
            if m.ns != "obstacles" or m.action != Marker.ADD:
                continue
            p, yaw = m.pose.position, _yaw(m.pose.orientation)
            c, s = math.cos(yaw), math.sin(yaw)
            if m.type == Marker.TRIANGLE_LIST:
                pts = [(p.x + c * q.x - s * q.y, p.y + s * q.x + c * q.y) for q in m.points]
            else:
                ex = abs(c) * m.scale.x / 2 + abs(s) * m.scale.y / 2
                ey = abs(s) * m.scale.x / 2 + abs(c) * m.scale.y / 2
                pts = [(p.x - ex, p.y - ey), (p.x + ex, p.y + ey)]
            for x, y in pts:
                lo = [min(lo[0], x), min(lo[1], y)]
                hi = [max(hi[0], x), max(hi[1], y)]
        if not (math.isfinite(lo[0]) and hi[0] - lo[0] > 2 * self.clearance and hi[1] - lo[1] > 2 * self.clearance):
            raise ValueError(
                "pro_dueling.gym: the simulator shows no obstacles to bound random tasks: give random_area=(xmin, xmax, ymin, ymax)"
            )
        self.random_area = (lo[0], hi[0], lo[1], hi[1])
        return self.random_area

    def _free(self, x, y):
        """Whether (x, y) has `clearance` m free all round (the laser looking
        both ways, as pd_train_sim's random tasks check)."""
        for yaw in (0.0, math.pi):
            scan, _ = self._teleport((x, y, yaw))
            r = np.asarray(scan.ranges, dtype=np.float32)
            r = np.where(r == -np.inf, np.float32(0.0), r)
            r = r[~np.isnan(r)]
            if r.size and float(r.min()) < self.clearance:
                return False
        return True

    def _sample_point(self, near=None):
        xmin, xmax, ymin, ymax = self._area()
        m = self.clearance
        for _ in range(500):
            x = float(self.np_random.uniform(xmin + m, xmax - m))
            y = float(self.np_random.uniform(ymin + m, ymax - m))
            if near is not None:
                d = math.hypot(x - near[0], y - near[1])
                if d < self.distance[0] or d > self.distance[1]:
                    continue
            if self._free(x, y):
                return (x, y)
        return None

    def _draw_task(self):
        for _ in range(100):
            s = self._sample_point()
            if s is None:
                continue
            g = self._sample_point(s)
            if g is None:
                continue
            yaw = float(self.np_random.uniform(-math.pi, math.pi))
            return (s[0], s[1], yaw), g
        raise RuntimeError("pro_dueling.gym: found no free start and goal in area %r" % (self.random_area,))

    # ----- gymnasium API -----

    def reset(self, *, seed=None, options=None):
        """Starts an episode. Start and goal: `options["start"]` ((x, y,
        yaw)) and `options["goal"]` ((x, y)) if given, else
        `options["task"]` or the env's task: a named task's start and goal,
        or for "random" a fresh draw from `self.np_random` (seeded by
        `seed`): start and goal uniform in the area shrunk by `clearance`,
        each redrawn until the laser sees nothing closer than `clearance`
        from there looking both ways, the goal redrawn until it lies
        `distance` m from the start, the start heading uniform in [-pi, pi)."""
        super().reset(seed=seed)
        options = options or {}
        task = options.get("task", self.task_name)
        self._wait_for_command_subscriber()
        if not self.lockstep:
            self._send(0.0, 0.0)
        if "start" in options or "goal" in options:
            if "start" not in options or "goal" not in options:
                raise ValueError("reset options: give both start and goal")
            start = tuple(float(v) for v in options["start"])
            start = start + (0.0,) * (3 - len(start))
            goal = (float(options["goal"][0]), float(options["goal"][1]))
        elif task == "random":
            start, goal = self._draw_task()
        else:
            if task not in self.tasks:
                raise ValueError("task %r: not in the task list nor 'random'" % (task,))
            start, goal = self.tasks[task]["start"], self.tasks[task]["goal"]
        self._start, self._goal = tuple(start[:3]), tuple(goal)
        if task in self.tasks and self.tasks[task]["dynamic"]:
            # As train_node does: the moving obstacles start again (with the
            # next episode's draws) before the goal is placed.
            self._reset_world()
        self._place_goal(self._goal)
        scan, odom = self._teleport(self._start)
        self._steps = 0
        self._done = False
        obs, _, info = self._observe(scan, odom)
        return obs, info

    def step(self, action):
        if self._done:
            raise RuntimeError("pro_dueling.gym: the episode has ended: call reset()")
        a = int(action)
        if not 0 <= a < self.action_space.n:
            raise ValueError("action %r: not in 0..%d" % (action, self.action_space.n - 1))
        linear, angular = self.actions["linear_speed"], self.actions["angular_speeds"][a]
        with self._scans.cv:
            n_scan = self._scans.count
            last = self._scans.items[-1][1] if self._scans.items else None
        with self._odoms.cv:
            n_odom = self._odoms.count
        before = _stamp(last) if last is not None else -math.inf
        self._send(linear, angular)
        scan = self._wait_msg(self._scans, n_scan, lambda m: True, "the scan after a command")
        t = _stamp(scan)
        if t + 1e-6 < before:
            self._done = True
            raise RuntimeError(
                "pro_dueling.gym: the simulator's clock went back from %.3f s to %.3f s during a step "
                "(restarted or reset by someone else): call reset()" % (before, t)
            )
        if self.lockstep:
            # The odometry of the same step: same stamp, on its own
            # connection, so it may arrive just after the scan.
            odom = self._wait_msg(
                self._odoms, n_odom, lambda m: abs(_stamp(m) - t) < 1e-9, "the odometry stamped like the scan"
            )
        else:
            odom = self._odom_near(t)
        self._steps += 1
        obs, f, info = self._observe(scan, odom)
        # The ROS interface reports no contacts; the laser test c_o decides
        # collisions, as in the Rust ROS client.
        reward, outcome = self.reward_fn.judge(f, contact=False)
        terminated = outcome is not None
        truncated = not terminated and self._steps >= self.max_steps
        if truncated:
            outcome = _state.TIMEOUT
        info["outcome"] = outcome
        info["reward"] = reward
        self._done = terminated or truncated
        return obs, reward * self.reward_scale, terminated, truncated, info

    def close(self):
        for name in self._topics:
            _unsubscribe(name)
        self._topics = []
        self._cmd.unregister()
        super().close()
