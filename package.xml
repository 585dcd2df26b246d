<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>pro_dueling</name>
  <version>0.1.0</version>
  <description>
    Local path planning for mobile robots with Pro-Dueling DQN (dueling network,
    SumTree prioritized replay, shaped reward) against plain DQN, with a
    Bullet-based Gazebo substitute. Written in Rust (rosrust).
  </description>
  <maintainer email="dev@example.invalid">pro_dueling developers</maintainer>
  <license>MIT</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>libbullet-dev</build_depend>
  <build_depend>pkg-config</build_depend>

  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>tf2_msgs</depend>
  <depend>visualization_msgs</depend>

  <exec_depend>rosbash</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rviz</exec_depend>
  <!-- The Python module pro_dueling (python/): the gymnasium environment
       (gymnasium itself is optional: scripts/setup.sh installs it). -->
  <exec_depend>rospy</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>liburdfdom-tools</test_depend>

  <export>
  </export>
</package>
