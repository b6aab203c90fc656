<!-- The slam_node on a live Kinect / Xtion with the topic names of openni2_launch and
     freenect_launch (depth registration on). driver:=openni2 or freenect also starts that driver
     (its package must be installed); driver:=none (the default) expects it to be running.
     The driver publishes camera_link -> the optical frames; base_to_camera publishes
     base_frame -> camera_link ("x y z yaw pitch roll", m and rad), empty for none. -->
<launch>
  <arg name="camera" default="camera" doc="the driver's namespace and frame prefix"/>
  <arg name="driver" default="none" doc="none, openni2 or freenect"/>
  <arg name="input" default="cloud" doc="cloud (depth_registered/points) or images (depth + rgb + camera_info)"/>
  <arg name="base_frame" default="base_link"/>
  <arg name="base_to_camera" default="0 0 0.5 0 0 0" doc="base_frame -> camera_link: x y z yaw pitch roll; empty: none"/>
  <arg name="config" default="$(find signature_slam)/config/default.yaml"/>
  <arg name="map_path" default=""/>
  <arg name="mode" default=""/>
  <arg name="use_odometry" default=""/>
  <arg name="manager" default="" doc="load the SlamNodelet into this manager (e.g. the driver's, camera/camera_nodelet_manager)"/>
  <arg name="rviz" default="false"/>

  <group if="$(eval arg('driver') == 'openni2')">
    <include file="$(find openni2_launch)/launch/openni2.launch">
      <arg name="camera" value="$(arg camera)"/>
      <arg name="depth_registration" value="true"/>
    </include>
  </group>
  <group if="$(eval arg('driver') == 'freenect')">
    <include file="$(find freenect_launch)/launch/freenect.launch">
      <arg name="camera" value="$(arg camera)"/>
      <arg name="depth_registration" value="true"/>
    </include>
  </group>
  <node if="$(eval arg('base_to_camera') != '')" pkg="tf2_ros" type="static_transform_publisher"
        name="$(arg camera)_base_link" args="$(arg base_to_camera) $(arg base_frame) $(arg camera)_link"/>

  <include file="$(find signature_slam)/launch/slam.launch">
    <arg name="config" value="$(arg config)"/>
    <arg name="input" value="$(arg input)"/>
    <arg name="cloud_topic" value="/$(arg camera)/depth_registered/points"/>
    <arg name="depth_topic" value="/$(arg camera)/depth_registered/image_raw"/>
    <arg name="colour_topic" value="/$(arg camera)/rgb/image_rect_color"/>
    <arg name="info_topic" value="/$(arg camera)/rgb/camera_info"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
    <arg name="map_path" value="$(arg map_path)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="use_odometry" value="$(arg use_odometry)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="rviz" value="$(arg rviz)"/>
  </include>
</launch>
