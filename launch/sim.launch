<launch>
  <!-- The Gazebo substitute: robot + world in pro_dueling's sim_node, with
       Gazebo's topics and /gazebo/* services. Examples:
         roslaunch pro_dueling sim.launch world:=mixed1 rviz:=true
         roslaunch pro_dueling sim.launch mode:=lockstep ns:=env0 seed:=3 -->
  <arg name="world" default="empty"
       doc="World: a name in the package's worlds/ folder (empty, discrete, u_shape, mixed1, mixed2, corridor, actor_crossing) or a path to a .world/.sdf file or a map_server .yaml map; empty (world:='') with task set: the task's world."/>
  <arg name="task" default=""
       doc="Task of config/tasks.yaml whose moving obstacles the simulator adds (e.g. mixed1_dynamic, corridor_people); they restart at every reset. Empty: none."/>
  <arg name="robot" default="$(find pro_dueling)/urdf/pro_dueling_burger.urdf"
       doc="URDF file of the robot (with Gazebo's diff-drive and laser tags). Also loaded into robot_description."/>
  <arg name="mode" default="realtime"
       doc="realtime (paced by real_time_factor), fast (as fast as the CPU allows) or lockstep (each cmd_vel advances exactly one control period, 0.2 s by default)."/>
  <arg name="real_time_factor" default="1.0"
       doc="Simulated seconds per wall second in realtime mode."/>
  <arg name="rviz" default="false"
       doc="Start rviz."/>
  <arg name="rviz_config" default="$(find pro_dueling)/rviz/pro_dueling.rviz"
       doc="rviz configuration used when rviz:=true."/>
  <arg name="ns" default="/"
       doc="Namespace of this simulator instance (e.g. env0): topics, /gazebo services, tf and the clock of the instance all move under it, so several run side by side on one master."/>
  <arg name="seed" default="0"
       doc="Seed of the simulator's random generator (laser and odometry noise)."/>
  <arg name="x" default="0.0" doc="Spawn x of the robot in the world, m."/>
  <arg name="y" default="0.0" doc="Spawn y of the robot in the world, m."/>
  <arg name="yaw" default="0.0" doc="Spawn heading of the robot, rad."/>
  <arg name="goal" default="none"
       doc="Goal to draw as a grey box, as &quot;[x, y]&quot; in m (none: no goal, or a spawned model named goal)."/>
  <arg name="required" default="true"
       doc="Stop the whole launch when the simulator stops."/>
  <arg name="respawn_on_crash" default="false"
       doc="Start the simulator again when it crashes (a signal or a panic; not after a clean or an error exit), at most 5 times a minute; train.launch sets it, so that a crash costs one episode."/>
  <arg name="exit_when_client_leaves" default="false"
       doc="Exit cleanly once the cmd_vel publisher that was there has gone (train.launch: the launch ends with the trainer)."/>
  <arg name="config" default="$(find pro_dueling)/config/sim.yaml"
       doc="YAML file with the other sim_node parameters (see src/ros/params.rs)."/>

  <!-- Every node follows the simulator's /clock. -->
  <param name="/use_sim_time" value="true"/>

  <group ns="$(arg ns)">
    <!-- Inside a namespace, tf and the clock are the instance's own
         (NS/tf, NS/clock); sim_node publishes them relative to its
         namespace, and these remaps make every node of the group (rviz,
         and rosrust's and rospy's own /clock subscriptions) use them. At the
         root namespace they are the usual /tf, /tf_static and /clock. -->
    <remap from="/tf" to="tf"/>
    <remap from="/tf_static" to="tf_static"/>
    <remap from="/clock" to="clock"/>

    <param name="robot_description" textfile="$(arg robot)"/>

    <node pkg="pro_dueling" type="sim_node" name="sim_node" output="screen" required="$(arg required)"
          args="$(eval '--respawn-on-crash' if str(arg('respawn_on_crash')).lower() in ('true', '1') else '')">
      <rosparam command="load" file="$(arg config)"/>
      <param name="exit_when_client_leaves" value="$(arg exit_when_client_leaves)"/>
      <param name="mode" value="$(arg mode)"/>
      <param name="real_time_factor" value="$(arg real_time_factor)"/>
      <param name="world" value="$(arg world)"/>
      <param name="task" value="$(arg task)"/>
      <param name="robot" value="$(arg robot)"/>
      <param name="seed" value="$(arg seed)"/>
      <param name="x" value="$(arg x)"/>
      <param name="y" value="$(arg y)"/>
      <param name="yaw" value="$(arg yaw)"/>
      <param name="package_root" value="$(find pro_dueling)"/>
      <rosparam if="$(eval arg('goal') != 'none')" param="goal" subst_value="true">$(arg goal)</rosparam>
    </node>

    <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
          args="-d $(arg rviz_config)"/>
  </group>
</launch>
