<?xml version="1.0"?>
<package format="3">
  <name>gazebo_msgs</name>
  <version>2.9.2</version>
  <description>The subset of Gazebo's gazebo_msgs definitions served by pro_dueling's sim_node, restated so md5sums match.</description>
  <maintainer email="dev@example.invalid">pro_dueling developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
</package>
