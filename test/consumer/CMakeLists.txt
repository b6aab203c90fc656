# A separate project that uses signature_slam as a user's package would: through
# find_package(signature_slam CONFIG) and the imported targets. consumer_core links the core
# library alone (it must stand without the simulator and the evaluation code); consumer_sim adds
# the simulator.
cmake_minimum_required(VERSION 3.16)
project(signature_slam_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(signature_slam CONFIG REQUIRED)
add_executable(consumer_core consumer_core.cpp)
target_link_libraries(consumer_core PRIVATE signature_slam::core)
add_executable(consumer_sim consumer_sim.cpp)
target_link_libraries(consumer_sim PRIVATE signature_slam::sim)
