<?xml version="1.0"?>
<!--
  pro_dueling_burger: a TurtleBot3-Burger-sized differential-drive robot
  written for this package (not the ROBOTIS description).

  Figures taken over, with their sources:
  - TurtleBot3 Burger specification (ROBOTIS e-Manual, "Specifications"):
    wheel separation 160 mm, wheel diameter 66 mm, overall height 192 mm,
    mass about 1 kg, LDS-01 range 120..3500 mm.
  - turtlebot3_gazebo (turtlebot3_description/urdf/turtlebot3_burger.gazebo.xacro):
    diff-drive plugin wheelAcceleration 1, wheelTorque 10, updateRate 30,
    odometrySource world; laser update_rate 5 Hz, range resolution 0.015 m,
    gaussian noise stddev 0.01 m, topic scan, frame base_scan.
  - turtlebot3_navigation (param/costmap_common_params_burger.yaml): the
    robot's half-width 0.105 m, used here as the radius of the collision
    envelope.

  Choices of this package:
  - The collision body is one upright cylinder of radius 0.105 m centred on
    the wheel axle, so collisions do not depend on heading and match the
    disc a planner assumes (Robot::footprint_radius = 0.105 m). The wheels
    and the caster lie inside it (their own collision shapes overlap it;
    the robot is one rigid body).
  - The laser sits on the axle centre (the real Burger's is 32 mm behind
    it), so that the scan origin is the point the state's goal distance and
    angle are measured from.
  - The laser sees only the front 180 degrees with 61 rays (3 degree
    spacing): the state needs 12 sector minima over that half, and a
    360-ray scan would cost about 6x more ray casts per step.

  Frames (REP-105): base_footprint on the ground under the axle centre,
  x forward, z up; base_link 10 mm above it.
-->
<robot name="pro_dueling_burger">

  <material name="dark_grey">
    <color rgba="0.25 0.25 0.25 1.0"/>
  </material>
  <material name="black">
    <color rgba="0.05 0.05 0.05 1.0"/>
  </material>
  <material name="light_grey">
    <color rgba="0.7 0.7 0.7 1.0"/>
  </material>

  <link name="base_footprint"/>

  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.010" rpy="0 0 0"/>
  </joint>

  <!-- Body: ground clearance 5 mm..165 mm above base_link (15..175 mm above the floor). -->
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.085" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.105" length="0.160"/>
      </geometry>
      <material name="dark_grey"/>
    </visual>
    <collision name="body">
      <origin xyz="0 0 0.085" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.105" length="0.160"/>
      </geometry>
    </collision>
    <!-- Solid cylinder, 0.8 kg: ixx = iyy = m (3 r^2 + h^2) / 12, izz = m r^2 / 2. -->
    <inertial>
      <origin xyz="0 0 0.085" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="3.9117e-03" ixy="0" ixz="0" iyy="3.9117e-03" iyz="0" izz="4.4100e-03"/>
    </inertial>
  </link>

  <!-- Wheels: the joint frame's z axis points along +y (roll -pi/2), so a
       positive joint velocity rolls the robot forward. Axle 23 mm above
       base_link = 33 mm (the wheel radius) above the floor. -->
  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left_link"/>
    <origin xyz="0 0.080 0.023" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="wheel_left_link">
    <visual>
      <geometry>
        <cylinder radius="0.033" length="0.018"/>
      </geometry>
      <material name="black"/>
    </visual>
    <collision name="wheel_left">
      <geometry>
        <cylinder radius="0.033" length="0.018"/>
      </geometry>
    </collision>
    <!-- Solid disc, 30 g, axis z. -->
    <inertial>
      <mass value="0.030"/>
      <inertia ixx="8.9775e-06" ixy="0" ixz="0" iyy="8.9775e-06" iyz="0" izz="1.6335e-05"/>
    </inertial>
  </link>

  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right_link"/>
    <origin xyz="0 -0.080 0.023" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="wheel_right_link">
    <visual>
      <geometry>
        <cylinder radius="0.033" length="0.018"/>
      </geometry>
      <material name="black"/>
    </visual>
    <collision name="wheel_right">
      <geometry>
        <cylinder radius="0.033" length="0.018"/>
      </geometry>
    </collision>
    <inertial>
      <mass value="0.030"/>
      <inertia ixx="8.9775e-06" ixy="0" ixz="0" iyy="8.9775e-06" iyz="0" izz="1.6335e-05"/>
    </inertial>
  </link>

  <!-- Rear caster ball, radius 10 mm, resting on the floor. -->
  <joint name="caster_back_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_back_link"/>
    <origin xyz="-0.080 0 0" rpy="0 0 0"/>
  </joint>

  <link name="caster_back_link">
    <visual>
      <geometry>
        <sphere radius="0.010"/>
      </geometry>
      <material name="light_grey"/>
    </visual>
    <collision name="caster_back">
      <geometry>
        <sphere radius="0.010"/>
      </geometry>
    </collision>
    <!-- Solid sphere, 5 g: i = 2 m r^2 / 5. -->
    <inertial>
      <mass value="0.005"/>
      <inertia ixx="2.0e-07" ixy="0" ixz="0" iyy="2.0e-07" iyz="0" izz="2.0e-07"/>
    </inertial>
  </link>

  <!-- Laser: scan plane 182 mm above the floor; housing top at 192 mm (the
       Burger's overall height). -->
  <joint name="scan_joint" type="fixed">
    <parent link="base_link"/>
    <child link="base_scan"/>
    <origin xyz="0 0 0.172" rpy="0 0 0"/>
  </joint>

  <link name="base_scan">
    <visual>
      <origin xyz="0 0 -0.005" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.035" length="0.030"/>
      </geometry>
      <material name="black"/>
    </visual>
    <collision name="laser_housing">
      <origin xyz="0 0 -0.005" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.035" length="0.030"/>
      </geometry>
    </collision>
    <!-- LDS-01 mass 0.114 kg (turtlebot3_description); solid cylinder. -->
    <inertial>
      <origin xyz="0 0 -0.005" rpy="0 0 0"/>
      <mass value="0.114"/>
      <inertia ixx="4.3463e-05" ixy="0" ixz="0" iyy="4.3463e-05" iyz="0" izz="6.9825e-05"/>
    </inertial>
  </link>

  <!-- Gazebo extension tags: a robot description written for Gazebo. -->
  <gazebo>
    <plugin name="pro_dueling_burger_controller" filename="libgazebo_ros_diff_drive.so">
      <commandTopic>cmd_vel</commandTopic>
      <odometryTopic>odom</odometryTopic>
      <odometryFrame>odom</odometryFrame>
      <odometrySource>world</odometrySource>
      <publishOdomTF>true</publishOdomTF>
      <robotBaseFrame>base_footprint</robotBaseFrame>
      <publishWheelTF>false</publishWheelTF>
      <publishTf>true</publishTf>
      <publishWheelJointState>true</publishWheelJointState>
      <updateRate>30</updateRate>
      <leftJoint>wheel_left_joint</leftJoint>
      <rightJoint>wheel_right_joint</rightJoint>
      <wheelSeparation>0.160</wheelSeparation>
      <wheelDiameter>0.066</wheelDiameter>
      <!-- m/s^2 at the wheel rim, as the plugin applies it. -->
      <wheelAcceleration>1.0</wheelAcceleration>
      <!-- N m per wheel. -->
      <wheelTorque>10</wheelTorque>
    </plugin>
  </gazebo>

  <gazebo reference="base_scan">
    <sensor type="ray" name="front_laser">
      <pose>0 0 0 0 0 0</pose>
      <visualize>false</visualize>
      <update_rate>5</update_rate>
      <ray>
        <scan>
          <horizontal>
            <!-- Front half: -pi/2..+pi/2 in 61 rays, 3 degrees apart. -->
            <samples>61</samples>
            <resolution>1</resolution>
            <min_angle>-1.5707963267948966</min_angle>
            <max_angle>1.5707963267948966</max_angle>
          </horizontal>
        </scan>
        <range>
          <min>0.12</min>
          <max>3.5</max>
          <resolution>0.015</resolution>
        </range>
        <noise>
          <type>gaussian</type>
          <mean>0.0</mean>
          <stddev>0.01</stddev>
        </noise>
      </ray>
      <plugin name="front_laser_controller" filename="libgazebo_ros_laser.so">
        <topicName>scan</topicName>
        <frameName>base_scan</frameName>
      </plugin>
    </sensor>
  </gazebo>

</robot>
