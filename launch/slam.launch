<!-- The slam_node (or, with manager:=NAME, the SlamNodelet in that nodelet manager) with every
     parameter from a parameter file (config/default.yaml by default). Each argument below that
     defaults to "" is applied only when given: a value in your YAML file is never overridden by
     a default here. -->
<launch>
  <arg name="config" default="$(find signature_slam)/config/default.yaml" doc="parameter file (every section)"/>
  <arg name="name" default="slam_node" doc="node name (topics and services are under ~)"/>
  <arg name="manager" default="" doc="nodelet manager to load signature_slam/SlamNodelet into; empty: run the slam_node"/>

  <arg name="input" default="" doc="ros/input: cloud or images"/>
  <arg name="cloud_topic" default="" doc="ros/cloud_topic (PointCloud2)"/>
  <arg name="depth_topic" default="" doc="ros/depth_topic (input images)"/>
  <arg name="colour_topic" default="" doc="ros/colour_topic (input images)"/>
  <arg name="info_topic" default="" doc="ros/info_topic (input images)"/>
  <arg name="image_transport" default="" doc="~image_transport: raw, compressed, ... (input images)"/>
  <arg name="map_frame" default="" doc="ros/map_frame"/>
  <arg name="odom_frame" default="" doc="ros/odom_frame"/>
  <arg name="base_frame" default="" doc="ros/base_frame"/>
  <arg name="map_path" default="" doc="ros/map_path: SQLite map, loaded at start if it exists, saved at exit, every autosave period and on ~save_map"/>
  <arg name="mode" default="" doc="ros/mode: mapping or localization"/>
  <arg name="start" default="" doc="pipeline/start: relocalize (find the robot in a loaded map) or origin"/>
  <arg name="use_odometry" default="" doc="pipeline/use_odometry: true or false"/>
  <arg name="use_sim_time" default="" doc="/use_sim_time: true to follow /clock (a bag played with clock)"/>
  <arg name="rviz" default="false" doc="start rviz with rviz_config"/>
  <arg name="rviz_config" default="$(find signature_slam)/config/slam.rviz"/>

  <param if="$(eval arg('use_sim_time') != '')" name="/use_sim_time" value="$(arg use_sim_time)"/>

  <!-- The node's private parameters: the file first, then only the arguments given. -->
  <group ns="$(arg name)">
    <rosparam command="load" file="$(arg config)"/>
    <param if="$(eval arg('input') != '')" name="ros/input" value="$(arg input)"/>
    <param if="$(eval arg('cloud_topic') != '')" name="ros/cloud_topic" value="$(arg cloud_topic)"/>
    <param if="$(eval arg('depth_topic') != '')" name="ros/depth_topic" value="$(arg depth_topic)"/>
    <param if="$(eval arg('colour_topic') != '')" name="ros/colour_topic" value="$(arg colour_topic)"/>
    <param if="$(eval arg('info_topic') != '')" name="ros/info_topic" value="$(arg info_topic)"/>
    <param if="$(eval arg('image_transport') != '')" name="image_transport" value="$(arg image_transport)"/>
    <param if="$(eval arg('map_frame') != '')" name="ros/map_frame" value="$(arg map_frame)"/>
    <param if="$(eval arg('odom_frame') != '')" name="ros/odom_frame" value="$(arg odom_frame)"/>
    <param if="$(eval arg('base_frame') != '')" name="ros/base_frame" value="$(arg base_frame)"/>
    <param if="$(eval arg('map_path') != '')" name="ros/map_path" type="str" value="$(arg map_path)"/>
    <param if="$(eval arg('mode') != '')" name="ros/mode" value="$(arg mode)"/>
    <param if="$(eval arg('start') != '')" name="pipeline/start" value="$(arg start)"/>
    <param if="$(eval arg('use_odometry') != '')" name="pipeline/use_odometry" type="bool" value="$(arg use_odometry)"/>
  </group>

  <node if="$(eval arg('manager') == '')" pkg="signature_slam" type="slam_node" name="$(arg name)" output="screen">
    <env name="ROSCONSOLE_STDOUT_LINE_BUFFERED" value="1"/>
  </node>
  <node unless="$(eval arg('manager') == '')" pkg="nodelet" type="nodelet" name="$(arg name)" output="screen"
        args="load signature_slam/SlamNodelet $(arg manager)">
    <env name="ROSCONSOLE_STDOUT_LINE_BUFFERED" value="1"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
