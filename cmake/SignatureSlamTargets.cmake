# Helpers that every target of this package goes through.

# Warnings are errors on our own targets only; dependents never see these flags (PRIVATE).
function(signature_slam_strict target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror -Wshadow
                                           -Wnon-virtual-dtor -Wconversion -Wno-sign-conversion)
endfunction()

# The repository itself, and where the tests find the shared real data unless SIGNATURE_SLAM_DATA
# is set at run time. (Resolved through CMakeLists.txt: in the catkin workspace the package
# folder holds links.)
get_filename_component(SIGNATURE_SLAM_REPO_ROOT "${PROJECT_SOURCE_DIR}/CMakeLists.txt" REALPATH)
get_filename_component(SIGNATURE_SLAM_REPO_ROOT "${SIGNATURE_SLAM_REPO_ROOT}" DIRECTORY)
get_filename_component(SIGNATURE_SLAM_DEFAULT_DATA_DIR "${SIGNATURE_SLAM_REPO_ROOT}/../shared/data"
                       ABSOLUTE)

# One executable per source file, named after it (rosrun signature_slam <name>).
function(signature_slam_executable source link)
  get_filename_component(name "${source}" NAME_WE)
  add_executable(${name} ${source})
  signature_slam_strict(${name})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/nodes)
  target_link_libraries(${name} ${link} nlohmann_json::nlohmann_json CLI11::CLI11)
  if(NOT SIGNATURE_SLAM_CORE_ONLY)
    install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  endif()
endfunction()
