# Core-only builds with SIGNATURE_SLAM_MESSAGES=ON: the conversion of PointCloud2, Image and
# CameraInfo messages to library clouds, built without catkin against the ROS message headers and
# the three ROS libraries they need, so that the sanitizer build covers the parsing of untrusted
# messages. The catkin build compiles the same source into signature_slam_ros.
find_path(SIGNATURE_SLAM_SENSOR_MSGS_INCLUDE sensor_msgs/PointCloud2.h REQUIRED)
foreach(lib rostime roscpp_serialization cpp_common)
  find_library(SIGNATURE_SLAM_${lib}_LIBRARY ${lib} REQUIRED)
  list(APPEND SIGNATURE_SLAM_MESSAGE_LIBRARIES ${SIGNATURE_SLAM_${lib}_LIBRARY})
endforeach()
add_library(signature_slam_messages SHARED src/ros/cloud_msg.cpp)
signature_slam_strict(signature_slam_messages)
target_include_directories(signature_slam_messages SYSTEM PUBLIC ${SIGNATURE_SLAM_SENSOR_MSGS_INCLUDE})
target_link_libraries(signature_slam_messages PUBLIC signature_slam_core ${SIGNATURE_SLAM_MESSAGE_LIBRARIES}
                                              PRIVATE signature_slam_private)
