<!-- The slam_node with every parameter from a parameter file (config/default.yaml by default). -->
<launch>
  <arg name="config" default="$(find signature_slam)/config/default.yaml"/>
  <arg name="map_path" default="" doc="SQLite map: loaded at start if it exists, saved at exit and on ~save_map"/>
  <arg name="cloud_topic" default="/camera/depth_registered/points"/>
  <arg name="use_odometry" default="true"/>

  <node pkg="signature_slam" type="slam_node" name="slam_node" output="screen">
    <rosparam command="load" file="$(arg config)"/>
    <param name="ros/map_path" value="$(arg map_path)"/>
    <param name="ros/cloud_topic" value="$(arg cloud_topic)"/>
    <param name="pipeline/use_odometry" value="$(arg use_odometry)"/>
    <env name="ROSCONSOLE_STDOUT_LINE_BUFFERED" value="1"/>
  </node>
</launch>
