"""The learner's state vector and reward in Python, number for number the
Rust ones (`src/rl/state.rs` `StateBuilder::build`, `src/rl/reward.rs`
`RewardConfig::judge`), read from the same configuration file
(`config/agent.yaml`: the `state:`, `reward:`, `actions:` and
`trainer.max_steps` entries; a missing key takes the Rust default).

Needs numpy only (no ROS, no gymnasium). `tests/state_parity.py` checks it
against `tests/fixtures/state_parity.json`, which `tests/state_parity.rs`
checks against the Rust code.

Arithmetic follows the Rust code: ray angles and the goal terms in float64,
ranges and the state vector in float32 (`numpy.float32`), so both give the
same numbers up to the last bit of `hypot`.
"""

import math
import os

import numpy as np

PI = math.pi
FRAC_PI_2 = math.pi / 2.0

# The Rust defaults (`Default` impls of StateConfig, RewardConfig,
# ActionConfig, TrainerConfig::max_steps); config/agent.yaml overrides them.
STATE_DEFAULTS = {"sectors": 12, "fov_deg": 180.0, "normalize": True, "distance_scale": 5.0}
REWARD_DEFAULTS = {
    "kind": None,
    "heading": 1.0,
    "goal": 200.0,
    "collision": -200.0,
    "goal_distance": 0.2,
    "collision_distance": 0.18,
    "collision_rays": "scan",
    "use_contact": True,
    "scale": 0.005,
    "shaping": "none",
    "shaping_weight": 10.0,
    "late_heading": None,
    "late_heading_from_goals": None,
}
ACTION_DEFAULTS = {"linear_speed": 0.15, "angular_speeds": [-1.5, -0.75, 0.0, 0.75, 1.5]}
MAX_STEPS_DEFAULT = 400
ALGORITHM_DEFAULT = "pro_dueling"
REWARD_KINDS = ("paper", "sparse")

GOAL = "goal"
COLLISION = "collision"
TIMEOUT = "timeout"


def package_root():
    """The package folder this module belongs to (python/pro_dueling/.. /..),
    else the one rospkg finds."""
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(os.path.dirname(here))
    if os.path.isfile(os.path.join(root, "package.xml")):
        return root
    import rospkg  # an installed copy (catkin install space)

    return rospkg.RosPack().get_path("pro_dueling")


def wrap_angle(a):
    """Wraps an angle to [-pi, pi] as `rl::state::wrap_angle` does."""
    w = math.fmod(a + PI, 2.0 * PI)
    if w < 0.0:
        w += 2.0 * PI  # rem_euclid
    w -= PI
    if w > PI:
        w -= 2.0 * PI
    return w


def _f32(x):
    return np.float32(x)


def clean_range(r, range_max):
    """`+inf`/NaN -> range_max, `-inf`/negative -> 0, capped at range_max
    (float32)."""
    r = _f32(r)
    if math.isnan(r):
        return _f32(range_max)
    if r <= 0.0:
        return np.float32(0.0)
    return min(r, _f32(range_max))


def _merge(section, defaults, what):
    section = section or {}
    if not isinstance(section, dict):
        raise ValueError("%s: expected a mapping, got %r" % (what, section))
    unknown = sorted(set(section) - set(defaults))
    if unknown:
        raise ValueError("%s: unknown keys %s" % (what, ", ".join(unknown)))
    out = dict(defaults)
    out.update(section)
    return out


def state_config(section=None):
    """The `state:` section with defaults filled in, checked as
    `StateConfig::validate` checks it."""
    c = _merge(section, STATE_DEFAULTS, "state")
    c["sectors"] = int(c["sectors"])
    c["fov_deg"] = float(c["fov_deg"])
    c["distance_scale"] = float(c["distance_scale"])
    c["normalize"] = bool(c["normalize"])
    if not 1 <= c["sectors"] <= 255:
        raise ValueError("state.sectors = %r: must be between 1 and 255" % c["sectors"])
    if not 0.0 < c["fov_deg"] <= 360.0:
        raise ValueError("state.fov_deg = %r: must be in (0, 360]" % c["fov_deg"])
    if not (math.isfinite(c["distance_scale"]) and c["distance_scale"] > 0.0):
        raise ValueError("state.distance_scale = %r: must be positive" % c["distance_scale"])
    return c


def reward_config(section=None):
    """The `reward:` section with defaults filled in."""
    c = _merge(section, REWARD_DEFAULTS, "reward")
    for k in ("heading", "goal", "collision", "goal_distance", "collision_distance", "scale", "shaping_weight"):
        c[k] = float(c[k])
    c["use_contact"] = bool(c["use_contact"])
    if c["collision_rays"] not in ("scan", "state"):
        raise ValueError("reward.collision_rays = %r: not one of scan, state" % (c["collision_rays"],))
    if c["kind"] is not None and c["kind"] not in REWARD_KINDS:
        raise ValueError("reward.kind = %r: not one of paper, sparse" % c["kind"])
    if c["late_heading"] is not None or c["late_heading_from_goals"] is not None:
        # A schedule of the trainer (C from a run's Nth goal on): an
        # environment has no run whose goals it could count.
        raise ValueError("reward.late_heading = %r: a trainer schedule, not supported by the gym env (set it null)"
                         % (c["late_heading"],))
    return c


def action_config(section=None):
    """The `actions:` section (Table I) with defaults filled in."""
    c = _merge(section, ACTION_DEFAULTS, "actions")
    c["linear_speed"] = float(c["linear_speed"])
    c["angular_speeds"] = [float(w) for w in c["angular_speeds"]]
    if not c["angular_speeds"] or not all(math.isfinite(w) for w in c["angular_speeds"]):
        raise ValueError("actions.angular_speeds = %r: needs finite angular speeds" % c["angular_speeds"])
    return c


def reward_kind(reward, algorithm=ALGORITHM_DEFAULT):
    """`RlConfig::reward_kind`: the configured kind, else `sparse` for dqn
    and `paper` for the other algorithms."""
    if reward.get("kind") is not None:
        return reward["kind"]
    return "sparse" if algorithm == "dqn" else "paper"


def load_config(path=None):
    """Reads a learner configuration (default: the package's
    config/agent.yaml). Returns a dict with `state`, `reward`, `actions`
    (defaults filled in), `reward_kind` (resolved as the Rust trainer
    resolves it) and `max_steps` (`trainer.max_steps`)."""
    import yaml

    if path is None:
        path = os.path.join(package_root(), "config", "agent.yaml")
    with open(path) as f:
        doc = yaml.safe_load(f) or {}
    agent = doc.get("agent") or {}
    trainer = doc.get("trainer") or {}
    reward = reward_config(doc.get("reward"))
    return {
        "path": path,
        "state": state_config(doc.get("state")),
        "reward": reward,
        "actions": action_config(doc.get("actions")),
        "reward_kind": reward_kind(reward, agent.get("algorithm", ALGORITHM_DEFAULT)),
        "max_steps": int(trainer.get("max_steps", MAX_STEPS_DEFAULT)),
    }


class Features:
    """What the reward needs from one observation (`rl::state::Features`)."""

    __slots__ = ("goal_distance", "goal_bearing", "min_range", "min_state")

    def __init__(self, goal_distance, goal_bearing, min_range, min_state=None):
        self.goal_distance = goal_distance
        self.goal_bearing = goal_bearing
        self.min_range = min_range
        # The smallest of the state's sector readings (reward.collision_rays: state).
        self.min_state = min_range if min_state is None else min_state

    def __repr__(self):
        return "Features(goal_distance=%r, goal_bearing=%r, min_range=%r)" % (
            self.goal_distance,
            self.goal_bearing,
            self.min_range,
        )


class StateBuilder:
    """`rl::StateBuilder`: 12 sector minima over the front 180 degrees,
    `D_g`, `theta_g` (see docs/learner.md, "State")."""

    def __init__(self, config=None):
        self.cfg = state_config(config)
        self._layout_key = None
        self._sector_of_ray = None
        self._fallback = None

    @property
    def dim(self):
        return self.cfg["sectors"] + 2

    def _layout(self, n, angle_min, angle_increment):
        key = (n, angle_min, angle_increment)
        if key == self._layout_key:
            return
        sectors = self.cfg["sectors"]
        half = math.radians(self.cfg["fov_deg"]) / 2.0
        width = 2.0 * half / sectors
        angles = [wrap_angle(angle_min + i * angle_increment) for i in range(n)]
        tol = 1e-6
        sector_of_ray = [-1] * n
        seen = [False] * sectors
        for i, a in enumerate(angles):
            if a < -half - tol or a > half + tol:
                continue
            k = max(math.floor((a + half) / width + tol), 0)
            k = min(int(k), sectors - 1)
            sector_of_ray[i] = k
            seen[k] = True
        fallback = []
        for k in range(sectors):
            if seen[k] or n == 0:
                fallback.append(None)
                continue
            centre = -half + (k + 0.5) * width
            fallback.append(min(range(n), key=lambda i: abs(wrap_angle(angles[i] - centre))))
        self._layout_key = key
        self._sector_of_ray = np.asarray(sector_of_ray, dtype=np.intp)
        self._fallback = fallback

    def build(self, ranges, angle_min, angle_increment, range_max, pose, goal):
        """Builds (raw, input, features) from a scan's fields, the robot pose
        (x, y, yaw) in the goal's frame and the goal (x, y). `raw` is the
        paper's vector (m, m, rad), `input` the network input (normalised if
        configured); both float32 arrays of length `dim`. Raises ValueError
        where the Rust builder returns an error."""
        ranges = np.asarray(ranges, dtype=np.float32).ravel()
        angle_min = float(np.float32(angle_min))
        angle_increment = float(np.float32(angle_increment))
        range_max = np.float32(range_max)
        x, y, yaw = (float(v) for v in pose)
        if ranges.size == 0:
            raise ValueError("invalid observation: laser scan has no rays")
        if not (math.isfinite(range_max) and range_max > 0.0):
            raise ValueError("invalid observation: laser range_max = %r is not a positive number" % float(range_max))
        if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(yaw)):
            raise ValueError("invalid observation: non-finite robot pose %r" % ((x, y, yaw),))
        if not (math.isfinite(angle_min) and math.isfinite(angle_increment)):
            raise ValueError(
                "invalid observation: non-finite scan angles: angle_min = %r, angle_increment = %r"
                % (angle_min, angle_increment)
            )
        sectors = self.cfg["sectors"]
        self._layout(int(ranges.size), angle_min, angle_increment)
        # Cleaning, vectorised: NaN and +inf -> range_max, <= 0 (and -inf) -> 0.
        clean = np.where(np.isnan(ranges), range_max, ranges)
        clean = np.where(clean <= 0.0, np.float32(0.0), np.minimum(clean, range_max)).astype(np.float32)
        raw = np.full(sectors + 2, np.inf, dtype=np.float32)
        inside = self._sector_of_ray >= 0
        np.minimum.at(raw, self._sector_of_ray[inside], clean[inside])
        for k, i in enumerate(self._fallback):
            if i is not None:
                raw[k] = clean[i]
        min_range = np.float32(clean.min())
        dx = float(goal[0]) - x
        dy = float(goal[1]) - y
        goal_distance = math.hypot(dx, dy)
        goal_bearing = wrap_angle(math.atan2(dy, dx) - yaw)
        raw[sectors] = np.float32(goal_distance)
        raw[sectors + 1] = np.float32(goal_bearing)
        if self.cfg["normalize"]:
            inp = np.empty_like(raw)
            inp[:sectors] = raw[:sectors] / range_max
            inp[sectors] = np.float32(goal_distance / self.cfg["distance_scale"])
            inp[sectors + 1] = np.float32(goal_bearing / PI)
        else:
            inp = raw.copy()
        min_state = float(np.float32(raw[:sectors].min()))
        return raw, inp, Features(goal_distance, goal_bearing, float(min_range), min_state)


class Reward:
    """`RewardConfig::judge` for one resolved reward kind."""

    def __init__(self, config=None, kind="paper"):
        self.cfg = reward_config(config)
        if kind not in REWARD_KINDS:
            raise ValueError("reward kind %r: not one of paper, sparse" % (kind,))
        self.kind = kind

    def judge(self, features, contact=False):
        """(reward, outcome) of the state reached: outcome is "goal",
        "collision" (both terminal) or None. A collision wins over the goal
        in the same step."""
        c = self.cfg
        min_x = features.min_state if c["collision_rays"] == "state" else features.min_range
        collided = float(min_x) < c["collision_distance"] or (c["use_contact"] and bool(contact))
        if collided:
            outcome, r_t = COLLISION, c["collision"]
        elif features.goal_distance < c["goal_distance"]:
            outcome, r_t = GOAL, c["goal"]
        else:
            outcome, r_t = None, 0.0
        if self.kind == "paper":
            # Eq. 5: strict inequality, so exactly +-pi/2 gets -C.
            r_theta = c["heading"] if abs(features.goal_bearing) < FRAC_PI_2 else -c["heading"]
        else:
            r_theta = 0.0
        return r_theta + r_t, outcome
