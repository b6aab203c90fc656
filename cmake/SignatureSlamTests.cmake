# GoogleTest suites (one executable per test/unit/test_*.cpp), benchmarks, the consumer project
# and, in a catkin build, the rostest integration tests.
if(SIGNATURE_SLAM_CORE_ONLY)
  find_package(GTest REQUIRED)
endif()

add_library(signature_slam_test_common INTERFACE)
target_include_directories(signature_slam_test_common INTERFACE ${PROJECT_SOURCE_DIR}/test)
target_compile_definitions(signature_slam_test_common INTERFACE
  SIGNATURE_SLAM_DEFAULT_DATA_DIR="${SIGNATURE_SLAM_DEFAULT_DATA_DIR}")

function(signature_slam_unit_test source)
  get_filename_component(name "${source}" NAME_WE)
  if(SIGNATURE_SLAM_CORE_ONLY)
    add_executable(${name} ${source})
    target_link_libraries(${name} GTest::gtest_main)
    add_test(NAME ${name} COMMAND ${name})
  else()
    catkin_add_gtest(${name} ${source} TIMEOUT 600)
    target_link_libraries(${name} gtest_main)
  endif()
  signature_slam_strict(${name})
  target_link_libraries(${name} signature_slam_core signature_slam_test_common)
endfunction()

file(GLOB _unit_tests CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/test/unit/test_*.cpp")
foreach(source ${_unit_tests})
  signature_slam_unit_test(${source})
endforeach()

if(SIGNATURE_SLAM_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB _benchmarks CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/test/bench/bench_*.cpp")
  foreach(source ${_benchmarks})
    get_filename_component(name "${source}" NAME_WE)
    add_executable(${name} ${source})
    signature_slam_strict(${name})
    target_link_libraries(${name} signature_slam_core signature_slam_test_common
                          benchmark::benchmark)
  endforeach()
endif()

if(NOT SIGNATURE_SLAM_CORE_ONLY)
  # Tests of the ROS glue (test/ros/test_*.cpp) link the ROS library.
  file(GLOB _ros_tests CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/test/ros/test_*.cpp")
  foreach(source ${_ros_tests})
    signature_slam_unit_test(${source})
    get_filename_component(name "${source}" NAME_WE)
    target_link_libraries(${name} signature_slam_ros)
  endforeach()

  # A separate CMake project that links the package as a user would, configured, built and run
  # by the test suite (test/consumer/run_consumer_test.sh).
  add_test(NAME consumer_project
           COMMAND bash ${PROJECT_SOURCE_DIR}/test/consumer/run_consumer_test.sh
                   ${CATKIN_DEVEL_PREFIX} ${CMAKE_CURRENT_BINARY_DIR}/consumer_build)
  # rviz under Xvfb shows the landmarks (test/rviz; the screenshot stays in the build folder).
  add_test(NAME rviz_screenshot
           COMMAND bash ${PROJECT_SOURCE_DIR}/test/rviz/rviz_screenshot_test.sh
                   ${CMAKE_CURRENT_BINARY_DIR}/rviz_screenshot)
  set_tests_properties(rviz_screenshot PROPERTIES TIMEOUT 600)
  # evaluate_trajectory against evo_ape / evo_rpe on the TUM trajectories (test/evo), with the evo
  # that scripts/setup installs in the repository's build/venv.
  add_test(NAME evo_crosscheck
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/evo/evo_crosscheck.py
                   --tool $<TARGET_FILE:evaluate_trajectory>
                   --venv ${SIGNATURE_SLAM_REPO_ROOT}/build/venv
                   --default-data ${SIGNATURE_SLAM_DEFAULT_DATA_DIR})
  set_tests_properties(evo_crosscheck PROPERTIES TIMEOUT 300)
  # scripts/benchmark.py end to end on tiny sequences (plots to the build folder, no doc update).
  add_test(NAME benchmark_smoke
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/benchmark.py --quick
                   --work ${CMAKE_CURRENT_BINARY_DIR}/benchmark_smoke)
  set_tests_properties(benchmark_smoke PROPERTIES TIMEOUT 600 ENVIRONMENT
                       "PATH=${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}:$ENV{PATH}")
  find_package(rostest REQUIRED)
  file(GLOB _rostests CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/test/rostest/*.test")
  foreach(launch ${_rostests})
    add_rostest(${launch} DEPENDENCIES signature_slam_ros)
  endforeach()
endif()
