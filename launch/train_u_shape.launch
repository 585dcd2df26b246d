<launch>
  <!-- The paper's experiment in the u_shape world (config/tasks.yaml): trains
       Pro-Dueling DQN (or algorithm:=dqn, ...) headless with the paper's
       settings and finishes with its plots. -->
  <arg name="algorithm" default="pro_dueling" doc="pro_dueling, dqn, dueling or per."/>
  <arg name="reward" default="" doc="paper or sparse; empty = the configuration's choice for the algorithm."/>
  <arg name="seed" default="1" doc="Seed of learner and simulator."/>
  <arg name="episodes" default="0" doc="Episodes; 0 = the paper's number for this world."/>
  <arg name="run_dir" default="" doc="Run directory; empty = PACKAGE/runs/u_shape_ALGORITHM_seedSEED."/>
  <arg name="resume" default="false" doc="Continue a killed run from its checkpoint."/>
  <arg name="overwrite" default="false" doc="Start again in run_dir even if it holds a run (or files that are not a run)."/>
  <arg name="config" default="$(find pro_dueling)/config/agent.yaml" doc="Learner configuration; config/agent_paper.yaml is the paper's protocol read literally."/>
  <arg name="mode" default="lockstep" doc="Simulator mode: lockstep, fast or realtime."/>
  <arg name="required" default="true" doc="Stop the launch when training ends (see train.launch); scripts/main.sh sets false and runs its own roscore."/>
  <arg name="rviz" default="false" doc="Show the training in rviz."/>
  <include file="$(find pro_dueling)/launch/train.launch">
    <arg name="task" value="u_shape"/>
    <arg name="x" value="-2.0"/>
    <arg name="y" value="0.0"/>
    <arg name="algorithm" value="$(arg algorithm)"/>
    <arg name="reward" value="$(arg reward)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="episodes" value="$(arg episodes)"/>
    <arg name="run_dir" value="$(arg run_dir)"/>
    <arg name="resume" value="$(arg resume)"/>
    <arg name="overwrite" value="$(arg overwrite)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="required" value="$(arg required)"/>
    <arg name="rviz" value="$(arg rviz)"/>
  </include>
</launch>
