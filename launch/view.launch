<launch>
  <!-- rviz on a running simulation, possibly from another machine:
         export ROS_MASTER_URI=http://SIM_HOST:11311 ROS_HOSTNAME=THIS_HOST
         roslaunch pro_dueling view.launch            (or ns:=env0) -->
  <arg name="ns" default="/"
       doc="Namespace of the simulator instance to view (as given to sim.launch)."/>
  <arg name="config" default="$(find pro_dueling)/rviz/pro_dueling.rviz"
       doc="rviz configuration."/>
  <param name="/use_sim_time" value="true"/>
  <group ns="$(arg ns)">
    <remap from="/tf" to="tf"/>
    <remap from="/tf_static" to="tf_static"/>
    <remap from="/clock" to="clock"/>
    <node pkg="rviz" type="rviz" name="rviz" args="-d $(arg config)"/>
  </group>
</launch>
