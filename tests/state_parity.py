#!/usr/bin/python3
"""State and reward parity, the Python side: `pro_dueling.state` (used by
the gymnasium environment) gives the same state vectors, features, rewards
and outcomes as the Rust learner for every case of
tests/fixtures/state_parity.json (written and checked against the Rust code
by tests/state_parity.rs), to 1e-5, and loads the configuration files to the
values the Rust loader gives. Run by scripts/test.sh as

    bash scripts/env.sh /usr/bin/python3 tests/state_parity.py

(numpy and PyYAML only; no ROS master, no gymnasium).
"""

import json
import math
import os
import sys
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "python"))
from pro_dueling import state  # noqa: E402

FIXTURE = os.path.join(ROOT, "tests", "fixtures", "state_parity.json")


def range_value(v):
    return {"inf": math.inf, "-inf": -math.inf, "nan": math.nan}[v] if isinstance(v, str) else v


class StateParity(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with open(FIXTURE) as f:
            cls.fixture = json.load(f)
        cls.tol = cls.fixture["tolerance"]

    def test_configs_load_as_in_rust(self):
        for name, c in self.fixture["configs"].items():
            if c["file"] is None:
                continue
            with self.subTest(config=name):
                got = state.load_config(os.path.join(ROOT, c["file"]))
                self.assertEqual(got["state"], c["state"])
                self.assertEqual(got["reward"], c["reward"])
                self.assertEqual(got["reward_kind"], c["reward_kind"])
                self.assertEqual(got["actions"], c["actions"])
                self.assertEqual(got["max_steps"], c["max_steps"])

    def test_defaults_are_the_rust_defaults(self):
        d = self.fixture["configs"]["defaults"]
        self.assertEqual(state.state_config({}), d["state"])
        self.assertEqual(state.reward_config({}), d["reward"])
        self.assertEqual(state.action_config({}), d["actions"])
        self.assertEqual(state.MAX_STEPS_DEFAULT, d["max_steps"])
        self.assertEqual(state.reward_kind(state.reward_config({})), d["reward_kind"])

    def test_every_case_matches(self):
        cases = self.fixture["cases"]
        self.assertGreaterEqual(len(cases), 24)
        failures = []
        for n, case in enumerate(cases):
            c = self.fixture["configs"][case["config"]]
            builder = state.StateBuilder(c["state"])
            reward = state.Reward(c["reward"], c["reward_kind"])
            ranges = [range_value(v) for v in case["ranges"]]
            raw, inp, f = builder.build(
                ranges, case["angle_min"], case["angle_increment"], case["range_max"], case["pose"], case["goal"]
            )
            r, outcome = reward.judge(f, case["contact"])
            e = case["expected"]
            bad = []
            for key, got in (("raw_state", raw), ("state", inp)):
                want = e[key]
                if len(want) != len(got) or any(abs(w - float(g)) > self.tol for w, g in zip(want, got)):
                    bad.append("%s: fixture %s, Python %s" % (key, want, [float(g) for g in got]))
            for key, got in (
                ("goal_distance", f.goal_distance),
                ("goal_bearing", f.goal_bearing),
                ("min_range", f.min_range),
                ("min_state", f.min_state),
                ("reward", r),
            ):
                if abs(e[key] - got) > self.tol:
                    bad.append("%s: fixture %r, Python %r" % (key, e[key], got))
            if e["outcome"] != outcome:
                bad.append("outcome: fixture %r, Python %r" % (e["outcome"], outcome))
            if bad:
                failures.append("case %d (%s, %s): %s" % (n, case["config"], case["layout"], "; ".join(bad)))
        if failures:
            self.fail("%d of %d cases differ:\n%s" % (len(failures), len(cases), "\n".join(failures)))

    def test_bad_observations_are_errors(self):
        b = state.StateBuilder()
        with self.assertRaises(ValueError):
            b.build([], 0.0, 0.1, 3.5, (0, 0, 0), (1, 0))
        with self.assertRaises(ValueError):
            b.build([1.0], 0.0, 0.1, math.nan, (0, 0, 0), (1, 0))
        with self.assertRaises(ValueError):
            b.build([1.0], 0.0, 0.1, 3.5, (math.inf, 0, 0), (1, 0))
        with self.assertRaises(ValueError):
            state.state_config({"sectors": 0})
        with self.assertRaises(ValueError):
            state.reward_config({"kynd": "paper"})
        # The trainer's schedule of C is not the environment's to apply.
        with self.assertRaisesRegex(ValueError, "reward.late_heading = 0.5: a trainer schedule"):
            state.reward_config({"late_heading": 0.5, "late_heading_from_goals": 1})


if __name__ == "__main__":
    unittest.main()
