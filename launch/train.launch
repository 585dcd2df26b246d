<launch>
  <!-- Trains one algorithm on one task of config/tasks.yaml against sim_node,
       headless by default, and finishes with the run's plots. Examples:
         roslaunch pro_dueling train.launch task:=discrete algorithm:=dqn seed:=2
         roslaunch pro_dueling train.launch task:=mixed1 resume:=true
       The run directory holds config.yaml, episodes.csv, checkpoints/,
       model.safetensors, eval_path.csv, plots/ and summary.json. -->
  <arg name="task" default="mixed1"
       doc="Task in config/tasks.yaml: discrete, u_shape, mixed1, mixed2 (world, start, goal, episodes of the paper), or mixed1_dynamic (moving obstacles)."/>
  <arg name="algorithm" default="pro_dueling"
       doc="pro_dueling (dueling + SumTree PER + the paper's reward), dqn (the baseline), or the ablations dueling, per."/>
  <arg name="reward" default=""
       doc="paper or sparse; empty = the configuration's choice (paper for pro_dueling/dueling/per, sparse for dqn)."/>
  <arg name="seed" default="1" doc="Seed of the learner (network init, exploration, replay sampling) and of the simulator's noise."/>
  <arg name="episodes" default="0" doc="Episodes to train; 0 = the paper's number for the task."/>
  <arg name="run_dir" default="" doc="Run directory; empty = PACKAGE/runs/TASK_ALGORITHM_seedSEED."/>
  <arg name="resume" default="false" doc="Continue the run in run_dir from its last checkpoint (after a kill)."/>
  <arg name="overwrite" default="false" doc="Start again in run_dir even if it holds a run with episodes, or files that are not a run (both are errors otherwise)."/>
  <arg name="config" default="$(find pro_dueling)/config/agent.yaml" doc="Learner configuration (YAML)."/>
  <arg name="episode_ends" default=""
       doc="Also write where each training episode ended, and how many actions after its last random one, as CSV to this file (at the end or a stop); empty = no file."/>
  <arg name="mode" default="lockstep"
       doc="Simulator mode: lockstep (deterministic, as fast as the CPU allows), fast or realtime (as a Gazebo setup runs)."/>
  <arg name="rviz" default="false" doc="Show the training in rviz."/>
  <arg name="sim" default="true"
       doc="Start a simulator (sim.launch). false: attach to one that already runs in namespace ns (started with sim.launch, mode lockstep for lockstep training)."/>
  <arg name="ns" default="/" doc="Namespace of this simulator + trainer pair (several train side by side)."/>
  <arg name="world" default="" doc="World of the simulator; empty = the task's world (config/tasks.yaml)."/>
  <arg name="x" default="0.0" doc="Simulator spawn x (m); episodes start at the task's start anyway."/>
  <arg name="y" default="0.0" doc="Simulator spawn y (m)."/>
  <arg name="yaw" default="0.0" doc="Simulator spawn heading (rad)."/>
  <arg name="required" default="true"
       doc="Stop the whole launch when the trainer exits (roslaunch then prints its REQUIRED-process line after the trainer's summary). false: only the simulator follows the trainer out; the launch then ends by itself when it did not start the master (scripts/main.sh runs its own roscore for that), and compare.launch uses it for its two trainers."/>

  <include if="$(arg sim)" file="$(find pro_dueling)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <!-- The simulator adds the task's moving obstacles (if any). -->
    <arg name="task" value="$(arg task)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="ns" value="$(arg ns)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="x" value="$(arg x)"/>
    <arg name="y" value="$(arg y)"/>
    <arg name="yaw" value="$(arg yaw)"/>
    <!-- The simulator exits cleanly once its trainer has gone, so that
         nothing but the trainer needs to be required. -->
    <arg name="required" value="false"/>
    <arg name="exit_when_client_leaves" value="true"/>
    <!-- A simulator crash costs one episode: the simulator starts again and
         the trainer gives the cut episode up and runs it again. -->
    <arg name="respawn_on_crash" value="true"/>
  </include>

  <group ns="$(arg ns)">
    <remap from="/clock" to="clock"/>
    <node pkg="pro_dueling" type="train_node" name="train_node" output="screen" required="$(arg required)">
      <param name="task" value="$(arg task)"/>
      <param name="algorithm" value="$(arg algorithm)"/>
      <param name="reward" value="$(arg reward)"/>
      <param name="seed" value="$(arg seed)"/>
      <param name="episodes" value="$(arg episodes)"/>
      <param name="run_dir" value="$(arg run_dir)"/>
      <param name="resume" value="$(arg resume)"/>
      <param name="overwrite" value="$(arg overwrite)"/>
      <param name="config" value="$(arg config)"/>
      <param name="episode_ends" value="$(arg episode_ends)"/>
      <param name="package_root" value="$(find pro_dueling)"/>
      <param name="env/lockstep" value="$(eval arg('mode') == 'lockstep')"/>
    </node>
  </group>
</launch>
