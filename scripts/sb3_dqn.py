#!/usr/bin/python3
"""Trains Stable-Baselines3's DQN on the gymnasium environment
(pro_dueling.gym.ProDuelingEnv) against a running simulator.

    source scripts/env.sh
    roslaunch pro_dueling sim.launch mode:=lockstep world:=mixed1 &
    /usr/bin/python3 scripts/sb3_dqn.py --task mixed1 --steps 50000 --out runs/sb3_dqn_mixed1

Stable-Baselines3 (and with it PyTorch) is not a dependency of the package:
without it this script says how to install it and exits with status 2.
The model is saved as OUT/model.zip (SB3's format), with SB3's monitor log
OUT/monitor.csv (one line per episode: return, length).
"""

import argparse
import os
import sys

PIP = "/usr/bin/python3 -m pip install --break-system-packages stable-baselines3"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--task", default="mixed1", help="a task of config/tasks.yaml, or random (default: mixed1)")
    p.add_argument("--namespace", default="", help="the simulator's namespace (sim.launch ns:=...)")
    p.add_argument("--mode", default="lockstep", choices=("lockstep", "realtime", "fast"))
    p.add_argument("--steps", type=int, default=50000, help="environment steps to train (default: 50000)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--config", default=None, help="learner configuration (default: config/agent.yaml)")
    p.add_argument("--random-area", default=None, help="xmin,xmax,ymin,ymax for --task random")
    p.add_argument("--out", default="runs/sb3_dqn", help="output folder (default: runs/sb3_dqn)")
    a = p.parse_args()

    try:
        from stable_baselines3 import DQN
        from stable_baselines3.common.monitor import Monitor
    except ImportError as e:
        print(
            "sb3_dqn: Stable-Baselines3 is not installed (%s). It is not a dependency of pro_dueling; "
            "install it (with PyTorch, a large download) for Debian's Python with\n    %s\n"
            "or into a virtual environment made with `/usr/bin/python3 -m venv --system-site-packages VENV` "
            "(rospy comes from Debian) with `VENV/bin/pip install stable-baselines3`." % (e, PIP),
            file=sys.stderr,
        )
        return 2

    from pro_dueling.gym import ProDuelingEnv
    from pro_dueling.state import load_config

    area = tuple(float(v) for v in a.random_area.split(",")) if a.random_area else None
    os.makedirs(a.out, exist_ok=True)
    # The Rust trainer learns from reward.scale x the paper's reward (Q in
    # units of about 1); so does this (monitor.csv has the scaled returns).
    scale = load_config(a.config)["reward"]["scale"]
    env = ProDuelingEnv(
        task=a.task, namespace=a.namespace, mode=a.mode, config=a.config, random_area=area, reward_scale=scale
    )
    env = Monitor(env, os.path.join(a.out, "monitor.csv"))
    model = DQN(
        "MlpPolicy",
        env,
        learning_rate=1e-4,  # Table II
        buffer_size=100_000,
        learning_starts=128,
        batch_size=128,
        gamma=0.99,
        train_freq=1,
        target_update_interval=1000,
        exploration_fraction=min(1.0, 3000 / max(a.steps, 1)),  # epsilon 1 -> 0.05 in ~3,000 steps, as 0.999^t
        exploration_final_eps=0.05,
        policy_kwargs={"net_arch": [128, 64]},
        seed=a.seed,
        verbose=1,
    )
    model.learn(total_timesteps=a.steps)
    model.save(os.path.join(a.out, "model"))
    print("sb3_dqn: model in %s" % os.path.join(a.out, "model.zip"))
    env.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
