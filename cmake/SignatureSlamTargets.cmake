# Helpers that every target of this package goes through.

# Warnings are errors on our own targets only; dependents never see these flags (PRIVATE).
function(signature_slam_strict target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror -Wshadow
                                           -Wnon-virtual-dtor -Wconversion -Wno-sign-conversion)
endfunction()

# Where the tests find the shared real data unless SIGNATURE_SLAM_DATA is set at run time.
get_filename_component(_signature_slam_real_root "${PROJECT_SOURCE_DIR}" REALPATH)
get_filename_component(SIGNATURE_SLAM_DEFAULT_DATA_DIR "${_signature_slam_real_root}/../shared/data"
                       ABSOLUTE)
