# A separate project that uses signature_slam as a user's package would: through
# find_package(signature_slam CONFIG) and the imported target signature_slam::core.
cmake_minimum_required(VERSION 3.16)
project(signature_slam_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(signature_slam CONFIG REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE signature_slam::core)
