<?xml version="1.0"?>
<package format="3">
  <name>signature_slam</name>
  <version>0.1.0</version>
  <description>
    Lifelong landmark SLAM for RGB-D point clouds: environment signatures (Gaussian position x
    categorical colour x exponential angular signature) learned by a dependent Dirichlet-process
    mixture with Sequential Monte Carlo, divergence-based landmark matching, a compact SQLite
    landmark map and an EKF-SLAM filter.
  </description>
  <maintainer email="signature-slam@example.org">signature_slam developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <!-- ROS packages: the glue library's headers need the first group (exported), the node,
       the nodelet and the tools the second. -->
  <depend>roscpp</depend>
  <depend>rosbag</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>tf2_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>std_srvs</depend>
  <depend>message_filters</depend>
  <depend>image_transport</depend>
  <depend>diagnostic_updater</depend>
  <depend>diagnostic_msgs</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <!-- System libraries of the core library and the tools. -->
  <depend>eigen</depend>
  <depend>libpcl-all-dev</depend>
  <depend>sqlite3</depend>
  <depend>yaml-cpp</depend>
  <depend>libpng-dev</depend>
  <build_depend>nlohmann-json-dev</build_depend>
  <build_depend>cli11</build_depend>

  <exec_depend>rviz</exec_depend>
  <exec_depend>roslaunch</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>benchmark</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>diagnostic_msgs</test_depend>
  <test_depend>python3-matplotlib</test_depend>
  <test_depend>python3-numpy</test_depend>
  <test_depend>python3-sklearn</test_depend>
  <test_depend>xvfb</test_depend>
  <test_depend>imagemagick</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
