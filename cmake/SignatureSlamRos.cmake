# The ROS glue library (message and tf conversion, parameters, publishing) and the executables.
# Tools in nodes/tools/ use the core library only; nodes in nodes/ros/ use the ROS glue.
file(GLOB SIGNATURE_SLAM_ROS_SOURCES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/ros/*.cpp")
add_library(signature_slam_ros SHARED ${SIGNATURE_SLAM_ROS_SOURCES})
signature_slam_strict(signature_slam_ros)
target_include_directories(signature_slam_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(signature_slam_ros PUBLIC signature_slam_core ${catkin_LIBRARIES})
add_dependencies(signature_slam_ros ${catkin_EXPORTED_TARGETS})
install(TARGETS signature_slam_ros LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

function(signature_slam_executable source link)
  get_filename_component(name "${source}" NAME_WE)
  add_executable(${name} ${source})
  signature_slam_strict(${name})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/nodes)
  target_link_libraries(${name} ${link})
  install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endfunction()

file(GLOB _tools CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/nodes/tools/*.cpp")
foreach(source ${_tools})
  signature_slam_executable(${source} signature_slam_core)
endforeach()
file(GLOB _nodes CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/nodes/ros/*.cpp")
foreach(source ${_nodes})
  signature_slam_executable(${source} signature_slam_ros)
endforeach()

install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
