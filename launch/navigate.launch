<launch>
  <!-- A trained model driving the robot to a goal in sim_node: the goal is a
       launch argument, the task's goal, or clicked in rviz ("2D Nav Goal",
       /move_base_simple/goal, in the odom frame). Examples:
         roslaunch pro_dueling navigate.launch model:=runs/mixed1_pro_dueling_seed1 world:=empty goal_x:=2 goal_y:=1
         roslaunch pro_dueling navigate.launch world:=discrete x:=-2.5 y:=-2.5 rviz:=true     (then click goals)
         roslaunch pro_dueling corridor.launch                                                (the paper's real-scene test)
       Steps and metres are logged; each finished run is published as JSON on
       /navigate_node/result (latched) and the driven path on /navigate_node/path. -->
  <arg name="model" default="$(find pro_dueling)/models/trained/pro_dueling_random_tasks"
       doc="Trained model: a run directory (its model.safetensors, else checkpoints/last.safetensors) or a model file. Relative paths are taken from the package folder. Default: the small model shipped in models/trained/ (see its PROVENANCE.md)."/>
  <arg name="world" default="empty"
       doc="World of the simulator: a name in worlds/ (empty, discrete, u_shape, mixed1, mixed2, corridor) or a file."/>
  <arg name="goal_x" default="" doc="Goal x in the odom frame, m (with goal_y; empty: the task's goal, else wait for rviz)."/>
  <arg name="goal_y" default="" doc="Goal y in the odom frame, m."/>
  <arg name="task" default=""
       doc="Task of config/tasks.yaml (e.g. corridor): default goal, temporary obstacles for spawn_obstacles, the paper's numbers in the result. Set x, y, yaw to its start."/>
  <arg name="spawn_obstacles" default="false"
       doc="Spawn the task's temporary obstacles through /gazebo/spawn_sdf_model during the run (after spawn_after_steps steps)."/>
  <arg name="spawn_after_steps" default="10" doc="Steps driven before the temporary obstacles appear."/>
  <arg name="mode" default="realtime"
       doc="Simulator mode: realtime (as a Gazebo setup runs), fast, or lockstep (each cmd_vel advances one 0.2 s period; deterministic and as fast as the CPU allows)."/>
  <arg name="rviz" default="false" doc="Start rviz (its 2D Nav Goal tool sends goals to navigate_node)."/>
  <arg name="x" default="0.0" doc="Robot spawn x in the world, m."/>
  <arg name="y" default="0.0" doc="Robot spawn y in the world, m."/>
  <arg name="yaw" default="0.0" doc="Robot spawn heading, rad."/>
  <arg name="seed" default="0" doc="Seed of the simulator's laser noise."/>
  <arg name="goal_tolerance" default="" doc="At the goal within this many metres; empty: the model's c_d."/>
  <arg name="max_steps" default="1000" doc="Steps per goal before the run ends as a timeout."/>
  <arg name="result_file" default=""
       doc="Write each result as JSON here (and the path as NAME_path.csv beside it); relative to the package folder."/>
  <arg name="overwrite_result" default="false"
       doc="Allow result_file to replace a file that exists when the node starts (otherwise an error)."/>
  <arg name="exit_after_result" default="false"
       doc="Stop everything after the first result (scripted runs)."/>
  <arg name="sim" default="true" doc="Start sim_node; false: drive a simulator (or robot) that already runs."/>
  <arg name="ns" default="/" doc="Namespace of the simulator + navigator pair."/>

  <arg name="goal_given" value="$(eval arg('goal_x') != '' and arg('goal_y') != '')"/>

  <include if="$(arg sim)" file="$(find pro_dueling)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <!-- The simulator adds the task's moving obstacles (corridor_people). -->
    <arg name="task" value="$(arg task)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="ns" value="$(arg ns)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="x" value="$(arg x)"/>
    <arg name="y" value="$(arg y)"/>
    <arg name="yaw" value="$(arg yaw)"/>
    <arg if="$(arg goal_given)" name="goal" value="[$(arg goal_x), $(arg goal_y)]"/>
  </include>

  <group ns="$(arg ns)">
    <remap from="/clock" to="clock"/>
    <node pkg="pro_dueling" type="navigate_node" name="navigate_node" output="screen"
          required="$(arg exit_after_result)">
      <rosparam command="load" file="$(find pro_dueling)/config/navigate.yaml"/>
      <param name="model" value="$(arg model)"/>
      <rosparam if="$(arg goal_given)" param="goal" subst_value="true">[$(arg goal_x), $(arg goal_y)]</rosparam>
      <param if="$(eval arg('goal_tolerance') != '')" name="goal_tolerance" value="$(arg goal_tolerance)"/>
      <param name="max_steps" value="$(arg max_steps)"/>
      <param name="task" value="$(arg task)"/>
      <param name="spawn_obstacles" value="$(arg spawn_obstacles)"/>
      <param name="spawn_after_steps" value="$(arg spawn_after_steps)"/>
      <param name="result_file" value="$(arg result_file)"/>
      <param name="overwrite_result" value="$(arg overwrite_result)"/>
      <param name="exit_after_result" value="$(arg exit_after_result)"/>
      <param name="package_root" value="$(find pro_dueling)"/>
    </node>
  </group>
</launch>
