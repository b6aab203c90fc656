# The ROS glue library (message and tf conversion, parameters, publishing) and the executables.
# Executables in nodes/ros/ use the ROS glue (tools in nodes/tools/ are in SignatureSlamCore).
file(GLOB SIGNATURE_SLAM_ROS_SOURCES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/ros/*.cpp")
add_library(signature_slam_ros SHARED ${SIGNATURE_SLAM_ROS_SOURCES})
signature_slam_strict(signature_slam_ros)
target_include_directories(signature_slam_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(signature_slam_ros PUBLIC signature_slam_core ${catkin_LIBRARIES})
add_dependencies(signature_slam_ros ${catkin_EXPORTED_TARGETS})
install(TARGETS signature_slam_ros LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

file(GLOB _nodes CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/nodes/ros/*.cpp")
foreach(source ${_nodes})
  signature_slam_executable(${source} signature_slam_ros)
endforeach()

install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
