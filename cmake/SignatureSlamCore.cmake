# The core library: no ROS. Public headers need only Eigen; PCL, SQLite, yaml-cpp, libpng stay private
# (PCL headers only in the features sources).
file(GLOB SIGNATURE_SLAM_CORE_SOURCES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/core/*.cpp")
add_library(signature_slam_core SHARED ${SIGNATURE_SLAM_CORE_SOURCES})
add_library(signature_slam::core ALIAS signature_slam_core)
signature_slam_strict(signature_slam_core)
target_include_directories(signature_slam_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_include_directories(signature_slam_core SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(signature_slam_core PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(signature_slam_core
  PUBLIC Eigen3::Eigen
  PRIVATE ${PCL_LIBRARIES} SQLite::SQLite3 yaml-cpp PNG::PNG OpenMP::OpenMP_CXX)
if(NOT SIGNATURE_SLAM_CORE_ONLY)
  install(TARGETS signature_slam_core LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
  install(DIRECTORY include/signature_slam/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
endif()

# Offline tools (nodes/tools/*.cpp) need only the core library, so they build in both modes.
file(GLOB _tools CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/nodes/tools/*.cpp")
foreach(source ${_tools})
  signature_slam_executable(${source} signature_slam_core)
endforeach()
