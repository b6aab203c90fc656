<!-- Plays a recorded bag on simulated time, runs the slam_node on it, and optionally rviz.
     Every argument of slam.launch can be given too (applied only when given). -->
<launch>
  <arg name="bag" doc="the bag to play"/>
  <arg name="rate" default="1.0" doc="playback speed"/>
  <arg name="config" default="$(find signature_slam)/config/default.yaml"/>
  <arg name="input" default=""/>
  <arg name="cloud_topic" default=""/>
  <arg name="depth_topic" default=""/>
  <arg name="colour_topic" default=""/>
  <arg name="info_topic" default=""/>
  <arg name="map_frame" default=""/>
  <arg name="odom_frame" default=""/>
  <arg name="base_frame" default=""/>
  <arg name="map_path" default=""/>
  <arg name="mode" default=""/>
  <arg name="use_odometry" default=""/>
  <arg name="manager" default=""/>
  <arg name="rviz" default="false"/>
  <arg name="rviz_config" default="$(find signature_slam)/config/slam.rviz"/>

  <include file="$(find signature_slam)/launch/slam.launch" pass_all_args="true">
    <arg name="use_sim_time" value="true"/>
  </include>
  <!-- The delay lets the node and rviz subscribe before the first message. -->
  <node pkg="rosbag" type="play" name="player" args="--clock --delay 2 --rate $(arg rate) $(arg bag)"/>
</launch>
