<launch>
  <!-- The paper's comparison on one task: trains Pro-Dueling DQN and the
       baseline DQN side by side (one simulator + trainer pair per algorithm,
       in namespaces pro_dueling and dqn, same seed), then draws them
       together: reward per episode, success rate and both greedy paths over
       the world (Figs. 6/7, 9/10, 13/14), and table.md. Headless; on this
       2-core machine the two pairs share the cores. Examples:
         roslaunch pro_dueling compare.launch task:=mixed1 seed:=2
         roslaunch pro_dueling compare.launch task:=discrete episodes:=100
       Several seeds and all worlds: scripts/experiment.sh. -->
  <arg name="task" default="mixed1" doc="Task in config/tasks.yaml: discrete, u_shape, mixed1, mixed2."/>
  <arg name="seed" default="1" doc="Seed of both learners and both simulators."/>
  <arg name="episodes" default="0" doc="Episodes per algorithm; 0 = the paper's number for the task."/>
  <arg name="out" default="$(find pro_dueling)/runs/compare"
       doc="Output folder: OUT/TASK/ALGORITHM_seedSEED/ (run directories) and OUT/TASK/compare/ (figures, table.md)."/>
  <arg name="resume" default="false" doc="Continue both killed runs from their checkpoints."/>
  <arg name="config" default="$(find pro_dueling)/config/agent.yaml" doc="Learner configuration (YAML)."/>
  <arg name="mode" default="lockstep" doc="Simulator mode: lockstep, fast or realtime."/>

  <!-- Spawn at the task's start (config/tasks.yaml), as train_TASK.launch does. -->
  <arg name="x" default="$(eval {'discrete': -2.5, 'u_shape': -2.0, 'mixed1': -2.0, 'mixed2': -2.0}.get(arg('task'), 0.0))"
       doc="Simulator spawn x (m); episodes start at the task's start anyway."/>
  <arg name="y" default="$(eval {'discrete': -2.5, 'u_shape': 0.0, 'mixed1': 2.0, 'mixed2': -2.0}.get(arg('task'), 0.0))"
       doc="Simulator spawn y (m)."/>
  <arg name="dir" value="$(arg out)/$(arg task)"/>

  <include file="$(find pro_dueling)/launch/train.launch">
    <arg name="ns" value="pro_dueling"/>
    <arg name="algorithm" value="pro_dueling"/>
    <arg name="run_dir" value="$(arg dir)/pro_dueling_seed$(arg seed)"/>
    <arg name="required" value="false"/>
    <arg name="task" value="$(arg task)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="episodes" value="$(arg episodes)"/>
    <arg name="resume" value="$(arg resume)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="x" value="$(arg x)"/>
    <arg name="y" value="$(arg y)"/>
  </include>
  <include file="$(find pro_dueling)/launch/train.launch">
    <arg name="ns" value="dqn"/>
    <arg name="algorithm" value="dqn"/>
    <arg name="run_dir" value="$(arg dir)/dqn_seed$(arg seed)"/>
    <arg name="required" value="false"/>
    <arg name="task" value="$(arg task)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="episodes" value="$(arg episodes)"/>
    <arg name="resume" value="$(arg resume)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="x" value="$(arg x)"/>
    <arg name="y" value="$(arg y)"/>
  </include>

  <!-- Waits for both runs' summary.json, draws them together and ends the
       launch (required). -->
  <node pkg="pro_dueling" type="report_node" name="compare" output="screen" required="true"
        args="compare --wait --package $(find pro_dueling) --out $(arg dir)/compare
              $(arg dir)/pro_dueling_seed$(arg seed) $(arg dir)/dqn_seed$(arg seed)"/>
</launch>
