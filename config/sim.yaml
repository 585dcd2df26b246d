# Parameters of sim_node, loaded into its private namespace by
# launch/sim.launch (<rosparam command="load">). Launch arguments (mode, world,
# robot, seed, spawn pose) are set after this file and override it.
# Every key and its default is documented in src/ros/params.rs (SimNodeParams).

# Simulated seconds per wall second in realtime mode.
real_time_factor: 1.0
# /clock messages per simulated second in realtime and fast modes.
clock_rate: 100.0
# Trajectory marker: one point per 1 cm of travel, at most 10000 points.
trajectory_spacing: 0.01
trajectory_max_points: 10000
# Marker array refreshes per wall second while the trajectory grows.
marker_rate: 2.0
