"""pro_dueling for Python learners.

- `pro_dueling.gym`: `ProDuelingEnv`, a gymnasium environment over the
  simulator's ROS interface (needs rospy, gymnasium and gazebo_msgs; see the
  README, "Python learners: the gymnasium environment").
- `pro_dueling.state`: the Rust learner's state vector and reward
  (`StateBuilder`, `Reward`, `load_config`), numpy only.
"""
