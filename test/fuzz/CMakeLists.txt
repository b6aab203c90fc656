# libFuzzer targets (clang, -fsanitize=fuzzer,address,undefined) for the parsers of untrusted
# input: PCD files, PointCloud2 and Image messages, map files. A separate project, configured and
# run by scripts/fuzz; it compiles only the library sources these parsers need (listed below),
# with the fuzzer's coverage instrumentation.
cmake_minimum_required(VERSION 3.16)
project(signature_slam_fuzz CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "libFuzzer targets need clang (CXX=clang++)")
endif()
get_filename_component(ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)

set(SANITIZERS address,undefined)
add_compile_options(-g -O1 -fno-omit-frame-pointer -fno-sanitize-recover=all)
add_link_options(-fsanitize=fuzzer,${SANITIZERS})

# The parsers, instrumented for coverage.
add_library(fuzz_parsers STATIC
  ${ROOT}/src/io/depth_image.cpp
  ${ROOT}/src/io/lzf.cpp
  ${ROOT}/src/io/pcd_header.cpp
  ${ROOT}/src/io/pcd_io.cpp
  ${ROOT}/src/matching/map_codec.cpp
  ${ROOT}/src/matching/map_file.cpp
  ${ROOT}/src/matching/map_load.cpp
  ${ROOT}/src/matching/map_sqlite.cpp
  ${ROOT}/src/matching/map_store.cpp
  ${ROOT}/src/ros/cloud_msg.cpp)
target_compile_options(fuzz_parsers PUBLIC -fsanitize=fuzzer-no-link,${SANITIZERS})
target_include_directories(fuzz_parsers PUBLIC ${ROOT}/include ${ROOT}/src ${ROOT}/test)
target_link_libraries(fuzz_parsers PUBLIC Eigen3::Eigen SQLite::SQLite3 rostime
                                          roscpp_serialization cpp_common)

foreach(target fuzz_image fuzz_map fuzz_pcd fuzz_pointcloud2)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} fuzz_parsers)
endforeach()
