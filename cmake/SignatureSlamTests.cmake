# GoogleTest suites (test/unit/<module>/test_*.cpp, one executable each, listed below with the
# libraries each links beyond core), benchmarks, the consumer project and, in a catkin build, the
# ROS tests.
if(SIGNATURE_SLAM_CORE_ONLY)
  find_package(GTest REQUIRED)
endif()

add_library(signature_slam_test_common INTERFACE)
target_include_directories(signature_slam_test_common INTERFACE ${PROJECT_SOURCE_DIR}/test)
target_compile_definitions(signature_slam_test_common INTERFACE
  SIGNATURE_SLAM_DEFAULT_DATA_DIR="${SIGNATURE_SLAM_DEFAULT_DATA_DIR}"
  SIGNATURE_SLAM_SOURCE_DIR="${SIGNATURE_SLAM_REPO_ROOT}"
  SIGNATURE_SLAM_CORPUS_DIR="${SIGNATURE_SLAM_REPO_ROOT}/test/corpus"
  SIGNATURE_SLAM_FIXTURE_DIR="${SIGNATURE_SLAM_REPO_ROOT}/data/fixtures")

# pcl::VoxelGrid, StatisticalOutlierRemoval, SACSegmentation, NormalEstimation and
# FPFHEstimation on our types: the peer the features are checked and timed against.
add_library(signature_slam_pcl_reference STATIC ${PROJECT_SOURCE_DIR}/src/eval/pcl_reference.cpp)
signature_slam_strict(signature_slam_pcl_reference)
set_target_properties(signature_slam_pcl_reference PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(signature_slam_pcl_reference SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(signature_slam_pcl_reference PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(signature_slam_pcl_reference PUBLIC signature_slam_core signature_slam_private
                      PRIVATE ${PCL_LIBRARIES})

# signature_slam_unit_test(<module>/test_<name> [libraries...])
function(signature_slam_unit_test path)
  set(source ${PROJECT_SOURCE_DIR}/test/unit/${path}.cpp)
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
  # The work a test checks runs in the libraries (built -O3); the test's own code compiles in
  # about half the time at -O1, which is most of a clean build's test half.
  target_compile_options(${name} PRIVATE -O1)
  target_link_libraries(${name} signature_slam_core signature_slam_private signature_slam_test_common
                        ${ARGN})
endfunction()

signature_slam_unit_test(common/test_config)
signature_slam_unit_test(common/test_yaml_corpus)
signature_slam_unit_test(display/test_colour_display)
signature_slam_unit_test(display/test_ellipsoid)
signature_slam_unit_test(ekf/test_ekf_association)
signature_slam_unit_test(ekf/test_ekf_eviction)
signature_slam_unit_test(ekf/test_ekf_models)
signature_slam_unit_test(ekf/test_ekf_sim)
signature_slam_unit_test(ekf/test_ekf_slam)
signature_slam_unit_test(eval/test_association_evaluation signature_slam_eval)
signature_slam_unit_test(eval/test_clustering_metrics signature_slam_eval)
signature_slam_unit_test(eval/test_scene_evaluation signature_slam_eval)
signature_slam_unit_test(eval/test_trajectory_metrics signature_slam_eval)
signature_slam_unit_test(eval/test_trajectory_metrics_real signature_slam_eval)
signature_slam_unit_test(features/test_features)
signature_slam_unit_test(features/test_features_bad_input)
signature_slam_unit_test(features/test_features_data)
signature_slam_unit_test(features/test_features_pcl signature_slam_pcl_reference)
signature_slam_unit_test(features/test_features_planes)
signature_slam_unit_test(io/test_depth_image)
signature_slam_unit_test(io/test_image_io)
signature_slam_unit_test(io/test_pcd_corpus)
signature_slam_unit_test(io/test_pcd_io)
signature_slam_unit_test(io/test_pcd_io_pcl ${PCL_LIBRARIES})  # against PCL's own reader
target_include_directories(test_pcd_io_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(test_pcd_io_pcl PRIVATE ${PCL_DEFINITIONS})
signature_slam_unit_test(io/test_rgbd_sequence)
signature_slam_unit_test(io/test_trajectory_io)
signature_slam_unit_test(io/test_tum_corpus)
signature_slam_unit_test(matching/test_decision)
signature_slam_unit_test(matching/test_decision_continuation)
signature_slam_unit_test(matching/test_decision_real)
signature_slam_unit_test(matching/test_divergence)
signature_slam_unit_test(matching/test_map_corpus)
signature_slam_unit_test(matching/test_map_merge)
signature_slam_unit_test(matching/test_map_store)
signature_slam_unit_test(matching/test_relocalization)
signature_slam_unit_test(pipeline/test_cluster_fixture signature_slam_sim)
signature_slam_unit_test(pipeline/test_contact)
signature_slam_unit_test(pipeline/test_loss_watch)
signature_slam_unit_test(pipeline/test_outline)
signature_slam_unit_test(pipeline/test_pipeline signature_slam_sim)
signature_slam_unit_test(pipeline/test_pipeline_continuation signature_slam_sim signature_slam_eval)
signature_slam_unit_test(pipeline/test_pipeline_first_sight signature_slam_sim signature_slam_eval)
signature_slam_unit_test(pipeline/test_pipeline_sessions signature_slam_sim)
signature_slam_unit_test(pipeline/test_run_statistics)
signature_slam_unit_test(sampler/test_cluster_model)
signature_slam_unit_test(sampler/test_partition_posterior)
signature_slam_unit_test(sampler/test_sampler signature_slam_eval)
signature_slam_unit_test(sampler/test_split_merge)
signature_slam_unit_test(segmentation/test_segmentation signature_slam_sim signature_slam_eval)
signature_slam_unit_test(sim/test_simulator signature_slam_sim)
signature_slam_unit_test(sim/test_simulator_sequence signature_slam_sim)

# The tools on the hostile-input corpus (test/corpus/run_tools.py): exit 0 or a named error,
# never a crash.
function(signature_slam_corpus_test tool)
  add_test(NAME corpus_${tool}
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/corpus/run_tools.py
                   --tool $<TARGET_FILE:${tool}>)
endfunction()
foreach(tool cluster_cloud evaluate_trajectory extract_features map_tool)
  signature_slam_corpus_test(${tool})
endforeach()
add_test(NAME cluster_cloud_repeat
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/scripts/test_cluster_cloud_repeat.py
                 --tool $<TARGET_FILE:cluster_cloud>
                 --default-data ${SIGNATURE_SLAM_DEFAULT_DATA_DIR})

if(SIGNATURE_SLAM_BENCHMARKS)
  find_package(benchmark REQUIRED)
  function(signature_slam_benchmark name)
    add_executable(${name} ${PROJECT_SOURCE_DIR}/test/bench/${name}.cpp)
    signature_slam_strict(${name})
    target_link_libraries(${name} signature_slam_core signature_slam_test_common
                          benchmark::benchmark ${ARGN})
  endfunction()
  signature_slam_benchmark(bench_ekf)
  signature_slam_benchmark(bench_features signature_slam_pcl_reference)
  signature_slam_benchmark(bench_map)
  signature_slam_benchmark(bench_pipeline signature_slam_pcl_reference signature_slam_sim)
  signature_slam_benchmark(bench_sampler)
  signature_slam_benchmark(bench_simulator signature_slam_sim)
endif()

if(SIGNATURE_SLAM_CORE_ONLY AND SIGNATURE_SLAM_MESSAGES)
  signature_slam_unit_test(ros/test_cloud_msg signature_slam_messages)
  signature_slam_unit_test(ros/test_msg_corpus signature_slam_messages)
endif()

if(NOT SIGNATURE_SLAM_CORE_ONLY)
  # Tests of the ROS glue link the ROS library.
  signature_slam_unit_test(ros/test_cloud_msg signature_slam_ros)
  signature_slam_unit_test(ros/test_map_keeper signature_slam_ros)
  signature_slam_unit_test(ros/test_node_status signature_slam_ros)
  signature_slam_unit_test(ros/test_rgbd_sync signature_slam_ros)
  signature_slam_unit_test(ros/test_msg_corpus signature_slam_ros)
  signature_slam_corpus_test(process_bag)
  # The committed corpus is what test/corpus/generate.py makes (it needs Debian's ROS Python).
  add_test(NAME corpus_generated
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/corpus/generate.py --check)

  # A separate CMake project that links the package as a user would, configured, built and run
  # by the test suite (test/consumer/run_consumer_test.sh).
  add_test(NAME consumer_project
           COMMAND bash ${PROJECT_SOURCE_DIR}/test/consumer/run_consumer_test.sh
                   ${CATKIN_DEVEL_PREFIX} ${CMAKE_CURRENT_BINARY_DIR}/consumer_build)
  # slam.launch applies an argument only when given (test/launch).
  add_test(NAME launch_args
           COMMAND bash ${PROJECT_SOURCE_DIR}/test/launch/launch_args_test.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/launch_args)
  # The install space on its own (test/install): tools, process_bag, nodelet plugin, slam.launch.
  add_test(NAME install_space
           COMMAND bash ${PROJECT_SOURCE_DIR}/test/install/install_space_test.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/install_space)
  set_tests_properties(install_space PROPERTIES TIMEOUT 600)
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
  # benchmark_sessions.py end to end on tiny sessions in two rooms other than the default (--seed):
  # it exits 1 when localisation mode changed the map file; no doc update.
  add_test(NAME benchmark_sessions_smoke
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/benchmark_sessions.py --quick
                   --seed 21,31 --work ${CMAKE_CURRENT_BINARY_DIR}/benchmark_sessions_smoke)
  set_tests_properties(benchmark_sessions_smoke PROPERTIES TIMEOUT 300 ENVIRONMENT
                       "PATH=${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}:$ENV{PATH}")
  # benchmark.py's plausibility check of the figures, on made-up results.
  add_test(NAME benchmark_check
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/scripts/test_benchmark_check.py)
  find_package(rostest REQUIRED)
  foreach(launch images.test loop.test node.test nodelet.test relocalize.test robustness.test)
    add_rostest(${PROJECT_SOURCE_DIR}/test/rostest/${launch}
                DEPENDENCIES signature_slam_ros signature_slam_nodelet)
  endforeach()
endif()
