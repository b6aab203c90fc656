# The ROS-free libraries, one folder per module in src/ and include/signature_slam/:
#  - signature_slam_core: what a user links to do SLAM (common, io, features, segmentation,
#    sampler, matching, ekf, pipeline, display). Public headers need only Eigen; SQLite,
#    yaml-cpp, libpng stay private. No PCL.
#  - signature_slam_sim: the simulated Kinect sequences (sim).
#  - signature_slam_eval: metrics, association scoring and scene evaluation (eval); with PCL
#    found, PCL's supervoxels + LCCP as the segmentation peer (lccp_reference.cpp).
# The PCL reference chain that tests and benchmarks compare the features with
# (src/eval/pcl_reference.cpp, the one heavy PCL template unit) is built with the tests only
# (cmake/SignatureSlamTests.cmake), so the node and the tools never wait for it.
# Private headers stay in src/<module>/; the libraries and the tests include them as
# "<module>/<name>.hpp" through signature_slam_private.

set(SIGNATURE_SLAM_CORE_SOURCES
  src/common/config.cpp
  src/common/yaml_params.cpp
  src/display/colour_display.cpp
  src/display/ellipsoid.cpp
  src/ekf/measurement_model.cpp
  src/ekf/pose_model.cpp
  src/ekf/slam.cpp
  src/ekf/slam_association.cpp
  src/ekf/slam_update.cpp
  src/features/colour.cpp
  src/features/descriptors.cpp
  src/features/extractor.cpp
  src/features/filters.cpp
  src/features/grid.cpp
  src/features/voxel.cpp
  src/io/depth_image.cpp
  src/io/image_io.cpp
  src/io/lzf.cpp
  src/io/pcd_header.cpp
  src/io/pcd_io.cpp
  src/io/pcd_write.cpp
  src/io/rgbd_sequence.cpp
  src/io/trajectory_io.cpp
  src/matching/decision.cpp
  src/matching/decision_merge.cpp
  src/matching/divergence.cpp
  src/matching/map_codec.cpp
  src/matching/map_file.cpp
  src/matching/map_load.cpp
  src/matching/map_merge.cpp
  src/matching/map_sqlite.cpp
  src/matching/map_store.cpp
  src/matching/relocalization.cpp
  src/matching/relocalization_fit.cpp
  src/pipeline/contact.cpp
  src/pipeline/loss_watch.cpp
  src/pipeline/outline.cpp
  src/pipeline/pipeline.cpp
  src/pipeline/pipeline_relocalize.cpp
  src/pipeline/pose_covariance.cpp
  src/pipeline/run_statistics.cpp
  src/sampler/cluster_draws.cpp
  src/sampler/cluster_model.cpp
  src/sampler/frame.cpp
  src/sampler/particle.cpp
  src/sampler/predictive_cache.cpp
  src/sampler/sampler.cpp
  src/sampler/score.cpp
  src/sampler/split_merge.cpp
  src/segmentation/cells.cpp
  src/segmentation/regions.cpp
  src/segmentation/segmenter.cpp)

set(SIGNATURE_SLAM_SIM_SOURCES
  src/sim/camera.cpp
  src/sim/config.cpp
  src/sim/path.cpp
  src/sim/scene.cpp
  src/sim/simulator.cpp
  src/sim/world.cpp)

set(SIGNATURE_SLAM_EVAL_SOURCES
  src/eval/association_evaluation.cpp
  src/eval/clustering_metrics.cpp
  src/eval/scene_evaluation.cpp
  src/eval/trajectory_alignment.cpp
  src/eval/trajectory_metrics.cpp)

add_library(signature_slam_private INTERFACE)
target_include_directories(signature_slam_private INTERFACE ${PROJECT_SOURCE_DIR}/src)

add_library(signature_slam_core SHARED ${SIGNATURE_SLAM_CORE_SOURCES})
target_link_libraries(signature_slam_core
  PUBLIC Eigen3::Eigen
  PRIVATE SQLite::SQLite3 yaml-cpp PNG::PNG OpenMP::OpenMP_CXX)
add_library(signature_slam_sim SHARED ${SIGNATURE_SLAM_SIM_SOURCES})
target_link_libraries(signature_slam_sim PUBLIC signature_slam_core)
add_library(signature_slam_eval SHARED ${SIGNATURE_SLAM_EVAL_SOURCES})
target_link_libraries(signature_slam_eval PUBLIC signature_slam_core)
if(PCL_FOUND)
  target_sources(signature_slam_eval PRIVATE src/eval/lccp_reference.cpp)
  target_include_directories(signature_slam_eval SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(signature_slam_eval PRIVATE ${PCL_DEFINITIONS})
  target_link_libraries(signature_slam_eval PRIVATE ${PCL_LIBRARIES})
endif()

foreach(lib core sim eval)
  set(target signature_slam_${lib})
  add_library(signature_slam::${lib} ALIAS ${target})
  signature_slam_strict(${target})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
  target_link_libraries(${target} PRIVATE signature_slam_private)
  if(NOT SIGNATURE_SLAM_CORE_ONLY)
    install(TARGETS ${target} LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
  endif()
endforeach()
if(NOT SIGNATURE_SLAM_CORE_ONLY)
  # Only public headers live in include/ (private ones are in src/<module>/); the LCCP peer's
  # header only when its library is built.
  set(header_filter)
  if(NOT PCL_FOUND)
    set(header_filter PATTERN lccp_reference.hpp EXCLUDE)
  endif()
  install(DIRECTORY include/signature_slam/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
          ${header_filter})
endif()

# Offline tools (nodes/tools/) need only the ROS-free libraries, so they build in both modes.
if(PCL_FOUND)
  signature_slam_executable(nodes/tools/cluster_cloud.cpp signature_slam_eval)
endif()
signature_slam_executable(nodes/tools/ekf_replay.cpp signature_slam_core)
signature_slam_executable(nodes/tools/evaluate_trajectory.cpp signature_slam_eval)
signature_slam_executable(nodes/tools/extract_features.cpp signature_slam_core)
signature_slam_executable(nodes/tools/map_tool.cpp signature_slam_core)
signature_slam_executable(nodes/tools/simulate_sequence.cpp signature_slam_sim)
