# The ROS glue library (message and tf conversion, parameters, publishing, the node) and the
# executables of nodes/ros/. The node links the core library only; scoring against ground truth
# is process_bag's.
add_library(signature_slam_ros SHARED
  src/ros/bag_writer.cpp
  src/ros/cloud_msg.cpp
  src/ros/map_keeper.cpp
  src/ros/markers.cpp
  src/ros/node_config.cpp
  src/ros/node_status.cpp
  src/ros/rgbd_sync.cpp
  src/ros/ros_config.cpp
  src/ros/ros_params.cpp
  src/ros/slam_driver.cpp
  src/ros/slam_node.cpp)
signature_slam_strict(signature_slam_ros)
target_include_directories(signature_slam_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(signature_slam_ros PUBLIC signature_slam_core ${catkin_LIBRARIES}
                                         PRIVATE signature_slam_private)
add_dependencies(signature_slam_ros ${catkin_EXPORTED_TARGETS})
install(TARGETS signature_slam_ros LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

# The nodelet signature_slam/SlamNodelet: the same SlamNode in a nodelet manager's process (no
# serialisation of the camera's clouds). A plugin library, found through nodelet_plugins.xml.
add_library(signature_slam_nodelet MODULE src/ros/slam_nodelet.cpp)
signature_slam_strict(signature_slam_nodelet)
target_link_libraries(signature_slam_nodelet signature_slam_ros signature_slam_private)
install(TARGETS signature_slam_nodelet LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

signature_slam_executable(nodes/ros/slam_node.cpp signature_slam_ros)
signature_slam_executable(nodes/ros/make_bag.cpp signature_slam_ros)
signature_slam_executable(nodes/ros/process_bag.cpp "signature_slam_ros;signature_slam_eval")
signature_slam_executable(nodes/ros/simulate_bag.cpp "signature_slam_ros;signature_slam_sim")

install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
