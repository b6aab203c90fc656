<!-- Plays a recorded bag on simulated time, runs the slam_node on it, and optionally rviz. -->
<launch>
  <arg name="bag" doc="the bag to play"/>
  <arg name="rviz" default="false"/>
  <arg name="rate" default="1.0"/>
  <arg name="config" default="$(find signature_slam)/config/default.yaml"/>
  <arg name="map_path" default=""/>
  <arg name="use_odometry" default="true"/>
  <arg name="rviz_config" default="$(find signature_slam)/config/slam.rviz"/>

  <param name="use_sim_time" value="true"/>
  <include file="$(find signature_slam)/launch/slam.launch">
    <arg name="config" value="$(arg config)"/>
    <arg name="map_path" value="$(arg map_path)"/>
    <arg name="use_odometry" value="$(arg use_odometry)"/>
  </include>
  <!-- The delay lets the node and rviz subscribe before the first message. -->
  <node pkg="rosbag" type="play" name="player" args="--clock --delay 2 --rate $(arg rate) $(arg bag)"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
