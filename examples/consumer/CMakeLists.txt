# A plain CMake project outside catkin that uses the installed haptic_exploration package.
cmake_minimum_required(VERSION 3.16)
project(haptic_exploration_consumer LANGUAGES CXX)
find_package(haptic_exploration 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE haptic_exploration::core)
