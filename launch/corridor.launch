<launch>
  <!-- The paper's real-scene test, in simulation: the building corridor
       (worlds/corridor.yaml, a map_server map), start (-4.5, 0), goal (3, 0),
       and the task's two temporary obstacles (a box and a bin on the
       start-goal line, config/tasks.yaml) spawned through
       /gazebo/spawn_sdf_model while the robot drives. The log ends with the
       steps and metres driven next to the paper's 7.835 m (Pro-Dueling) and
       8.563 m (DQN). Examples:
         roslaunch pro_dueling corridor.launch rviz:=true
         roslaunch pro_dueling corridor.launch model:=runs/mixed1_pro_dueling_seed1 mode:=lockstep result_file:=/tmp/corridor.json exit_after_result:=true -->
  <arg name="model" default="$(find pro_dueling)/models/trained/pro_dueling_random_tasks"
       doc="Trained model: a run directory or a model file (default: the shipped model, see models/trained/)."/>
  <arg name="mode" default="realtime" doc="Simulator mode: realtime, fast or lockstep."/>
  <arg name="rviz" default="false" doc="Start rviz."/>
  <arg name="spawn_after_steps" default="10" doc="Steps driven before the temporary obstacles appear."/>
  <arg name="seed" default="0" doc="Seed of the simulator's laser noise."/>
  <arg name="result_file" default="" doc="Write the result JSON (and NAME_path.csv) here."/>
  <arg name="overwrite_result" default="false" doc="Allow result_file to replace an existing file."/>
  <arg name="exit_after_result" default="false" doc="Stop everything after the run."/>

  <include file="$(find pro_dueling)/launch/navigate.launch">
    <arg name="model" value="$(arg model)"/>
    <arg name="world" value="corridor"/>
    <arg name="task" value="corridor"/>
    <arg name="x" value="-4.5"/>
    <arg name="y" value="0.0"/>
    <arg name="yaw" value="0.0"/>
    <arg name="goal_x" value="3.0"/>
    <arg name="goal_y" value="0.0"/>
    <arg name="spawn_obstacles" value="true"/>
    <arg name="spawn_after_steps" value="$(arg spawn_after_steps)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="result_file" value="$(arg result_file)"/>
    <arg name="overwrite_result" value="$(arg overwrite_result)"/>
    <arg name="exit_after_result" value="$(arg exit_after_result)"/>
  </include>
</launch>
