# Parameters of navigate_node, loaded into its private namespace by
# launch/navigate.launch (<rosparam command="load">). Launch arguments
# (model, goal, task, spawn_obstacles, result_file, ...) are set after this
# file and override it. Every key and its default is documented in
# src/ros/navigate/params.rs (NavigateParams).

# Commands per goal before the run ends as a timeout (200 s at 5 Hz).
max_steps: 1000
# Topics, relative to the node's namespace.
scan_topic: scan
odom_topic: odom
cmd_vel_topic: cmd_vel
# rviz's "2D Nav Goal" tool publishes here (relative, as in rviz/pro_dueling.rviz).
goal_topic: move_base_simple/goal
# Frames that coincide with sim_node's odometry frame (odometrySource world).
goal_frames: [odom, map, world]
# Temporary obstacles of ~task: spawned after this many steps, each only
# while the robot is at least this far (m) from it.
spawn_after_steps: 10
spawn_clearance: 0.6
# A progress line every this many steps (0 = start and end only).
log_every: 50
# Warn when no scan came this many wall seconds after a command.
step_timeout: 5.0
