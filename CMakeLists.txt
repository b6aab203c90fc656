cmake_minimum_required(VERSION 3.16)
project(signature_slam VERSION 0.1.0 LANGUAGES C CXX)

# Two ways to build this package:
#  - as a catkin package (the default; scripts/setup does it): core library, ROS glue, nodes,
#    tools, GoogleTest suites and rostest integration tests;
#  - SIGNATURE_SLAM_CORE_ONLY=ON: plain CMake, no ROS at all: the core library and its unit tests
#    (scripts/sanitize uses it for the sanitizer build); with SIGNATURE_SLAM_MESSAGES=ON also the
#    conversion of ROS messages (src/ros/cloud_msg.cpp, against Debian's sensor_msgs headers and
#    roscpp_serialization, no catkin) and its tests.
option(SIGNATURE_SLAM_CORE_ONLY "Build only the ROS-free core library and its unit tests" OFF)
option(SIGNATURE_SLAM_MESSAGES "Core-only build: add the ROS message conversion and its tests" OFF)
option(SIGNATURE_SLAM_BENCHMARKS "Build the Google Benchmark binaries" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(SignatureSlamTargets)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# PCL is needed only by the LCCP peer (eval's lccp_reference.cpp, cluster_cloud) and by the tests
# that compare with PCL: a workspace without tests (scripts/setup --demo) builds without it.
if(SIGNATURE_SLAM_CORE_ONLY OR NOT DEFINED CATKIN_ENABLE_TESTING OR CATKIN_ENABLE_TESTING)
  set(SIGNATURE_SLAM_PCL_REQUIRED REQUIRED)
endif()
find_package(PCL 1.10 ${SIGNATURE_SLAM_PCL_REQUIRED} QUIET
             COMPONENTS common io search kdtree filters features sample_consensus segmentation)
if(NOT PCL_FOUND)
  message(STATUS "PCL not found: cluster_cloud and PCL's LCCP peer (eval/lccp_reference.hpp) "
                 "are not built; scripts/setup installs libpcl-dev")
endif()
find_package(SQLite3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PNG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # the tools' JSON output
find_package(CLI11 CONFIG REQUIRED)     # the tools' command lines

# What the ROS glue's headers need (exported to dependents), and what only our executables use.
set(SIGNATURE_SLAM_ROS_DEPS roscpp rosbag tf2 tf2_ros tf2_eigen tf2_msgs sensor_msgs geometry_msgs
                            nav_msgs visualization_msgs std_srvs message_filters)
set(SIGNATURE_SLAM_ROS_PRIVATE_DEPS image_transport diagnostic_updater diagnostic_msgs nodelet
                                    pluginlib)
if(NOT SIGNATURE_SLAM_CORE_ONLY)
  find_package(catkin REQUIRED COMPONENTS ${SIGNATURE_SLAM_ROS_DEPS} ${SIGNATURE_SLAM_ROS_PRIVATE_DEPS})
  # The libraries are exported twice from one config file: catkin's variables
  # (signature_slam_LIBRARIES, ..._INCLUDE_DIRS) and, from the extras file, the imported targets
  # signature_slam::core, ::sim, ::eval and ::ros for find_package(signature_slam CONFIG).
  catkin_package(
    INCLUDE_DIRS include
    LIBRARIES signature_slam_core signature_slam_sim signature_slam_eval signature_slam_ros
    CATKIN_DEPENDS ${SIGNATURE_SLAM_ROS_DEPS}
    CFG_EXTRAS signature_slam-extras.cmake)
endif()

include(SignatureSlamCore)
if(NOT SIGNATURE_SLAM_CORE_ONLY)
  include(SignatureSlamRos)
elseif(SIGNATURE_SLAM_MESSAGES)
  include(SignatureSlamMessages)
endif()

if(SIGNATURE_SLAM_CORE_ONLY)
  enable_testing()
  include(SignatureSlamTests)
elseif(CATKIN_ENABLE_TESTING)
  include(SignatureSlamTests)
endif()
