<library path="lib/libsignature_slam_nodelet">
  <class name="signature_slam/SlamNodelet" type="signature_slam::ros_glue::SlamNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      The slam_node as a nodelet: RGB-D clouds (or depth + colour images) in, landmark map, pose,
      path and map -> odom out. Same parameters, topics and services as the slam_node.
    </description>
  </class>
</library>
