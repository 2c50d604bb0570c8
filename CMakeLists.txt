cmake_minimum_required(VERSION 3.16)
project(haptic_exploration VERSION 0.1.0 LANGUAGES CXX)

# One CMakeLists for two worlds: with catkin found, the package also builds its ROS nodes and
# exports the core through catkin_package; without it (-DCMAKE_DISABLE_FIND_PACKAGE_catkin=ON or
# no ROS installed) it is a plain CMake project that installs a relocatable CMake package.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_SHARED_LIBS "Build the core and sim as shared libraries" ON)
option(HAPTIC_EXPLORATION_BUILD_TESTS "Build the GoogleTest unit tests" ON)
option(HAPTIC_EXPLORATION_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(HAPTIC_EXPLORATION_BUILD_TOOLS "Build the command-line tools" ON)
option(HAPTIC_EXPLORATION_SANITIZE "Build everything with AddressSanitizer and UBSan" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(HapticExplorationWarnings)
include(GNUInstallDirs)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

if(HAPTIC_EXPLORATION_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- dependencies --------------------------------------------------------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(octomap REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Bullet REQUIRED)
find_package(Threads REQUIRED)

find_package(catkin QUIET)
set(HAPTIC_EXPLORATION_ROS_COMPONENTS
    roscpp nodelet pluginlib tf2 tf2_ros tf2_eigen sensor_msgs nav_msgs geometry_msgs
    visualization_msgs std_msgs std_srvs rosgraph_msgs message_filters message_generation
    dynamic_reconfigure)
if(catkin_FOUND)
  find_package(catkin REQUIRED COMPONENTS ${HAPTIC_EXPLORATION_ROS_COMPONENTS})
  # The package's own messages (changed map tiles, explorer status) and services; generated
  # before catkin_package so their include dir is exported with it.
  add_message_files(DIRECTORY msg)
  add_service_files(DIRECTORY srv)
  generate_messages(DEPENDENCIES std_msgs)
  # Thresholds that may be tuned while a mission runs (t_trav, F_trav, I_thr, speeds).
  generate_dynamic_reconfigure_options(cfg/ElevationMapper.cfg cfg/Explorer.cfg)
  catkin_package(
    INCLUDE_DIRS include
    LIBRARIES haptic_exploration_core haptic_exploration_sim
    CATKIN_DEPENDS roscpp nodelet tf2_ros sensor_msgs nav_msgs geometry_msgs visualization_msgs
                   std_msgs std_srvs message_runtime dynamic_reconfigure
    DEPENDS EIGEN3)
endif()

# ---- core: map, haptic, learning, planning, exploration (no ROS, no Bullet) ----------------------
file(GLOB HAPTIC_EXPLORATION_CORE_SOURCES CONFIGURE_DEPENDS
     src/*.cpp src/map/*.cpp src/haptic/*.cpp src/learning/*.cpp src/planning/*.cpp
     src/exploration/*.cpp)
add_library(haptic_exploration_core ${HAPTIC_EXPLORATION_CORE_SOURCES})
add_library(haptic_exploration::core ALIAS haptic_exploration_core)
set_target_properties(haptic_exploration_core PROPERTIES EXPORT_NAME core
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_compile_features(haptic_exploration_core PUBLIC cxx_std_17)
target_include_directories(haptic_exploration_core PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# OctoMap, OpenCV and yaml-cpp stay behind the core's .cpp files: a consumer of the map and the
# GP inherits only Eigen.
target_include_directories(haptic_exploration_core SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(haptic_exploration_core
    PUBLIC Eigen3::Eigen
    PRIVATE ${OCTOMAP_LIBRARIES} ${OpenCV_LIBS} yaml-cpp Threads::Threads)
haptic_exploration_set_warnings(haptic_exploration_core)

# ---- sim: Bullet hexapod world (never ROS) -------------------------------------------------------
file(GLOB HAPTIC_EXPLORATION_SIM_SOURCES CONFIGURE_DEPENDS src/sim/*.cpp)
if(NOT HAPTIC_EXPLORATION_SIM_SOURCES)
  set(HAPTIC_EXPLORATION_SIM_SOURCES src/sim/sim_version.cpp)
endif()
add_library(haptic_exploration_sim ${HAPTIC_EXPLORATION_SIM_SOURCES})
add_library(haptic_exploration::sim ALIAS haptic_exploration_sim)
set_target_properties(haptic_exploration_sim PROPERTIES EXPORT_NAME sim
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(haptic_exploration_sim SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
target_link_libraries(haptic_exploration_sim
    PUBLIC haptic_exploration_core
    PRIVATE ${BULLET_LIBRARIES} yaml-cpp ${OpenCV_LIBS})
# Where loadWorld("<name>") finds worlds/<name>.yaml without an environment variable.
target_compile_definitions(haptic_exploration_sim PRIVATE
    HAPTIC_EXPLORATION_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    HAPTIC_EXPLORATION_SHARE_DIR="${CMAKE_INSTALL_FULL_DATADIR}/haptic_exploration")
haptic_exploration_set_warnings(haptic_exploration_sim)

# ---- tools_common: code the tools share (figures, reports, argument parsing) -------------------
find_package(nlohmann_json 3 REQUIRED)
file(GLOB HAPTIC_EXPLORATION_TOOL_COMMON_SOURCES CONFIGURE_DEPENDS tools/common/*.cpp)
add_library(haptic_exploration_tools_common STATIC ${HAPTIC_EXPLORATION_TOOL_COMMON_SOURCES}
            tools/common/tool_common.hpp)
set_target_properties(haptic_exploration_tools_common PROPERTIES POSITION_INDEPENDENT_CODE ON
                      LINKER_LANGUAGE CXX)
target_include_directories(haptic_exploration_tools_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tools)
target_link_libraries(haptic_exploration_tools_common PUBLIC haptic_exploration_core
                      haptic_exploration_sim ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
haptic_exploration_set_warnings(haptic_exploration_tools_common)

# ---- tools: one program per tools/*.cpp ----------------------------------------------------------
if(HAPTIC_EXPLORATION_BUILD_TOOLS)
  file(GLOB HAPTIC_EXPLORATION_TOOL_SOURCES CONFIGURE_DEPENDS tools/*.cpp)
  foreach(tool_source ${HAPTIC_EXPLORATION_TOOL_SOURCES})
    get_filename_component(tool_name ${tool_source} NAME_WE)
    add_executable(${tool_name} ${tool_source})
    target_link_libraries(${tool_name} PRIVATE haptic_exploration_core haptic_exploration_sim
                          haptic_exploration_tools_common ${OpenCV_LIBS} yaml-cpp)
    haptic_exploration_set_warnings(${tool_name})
    set_target_properties(${tool_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
    list(APPEND HAPTIC_EXPLORATION_TOOLS ${tool_name})
  endforeach()
endif()

# ---- unit tests: one gtest program per test/<module>/ --------------------------------------------
if(HAPTIC_EXPLORATION_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB HAPTIC_EXPLORATION_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/test/*)
  foreach(test_dir ${HAPTIC_EXPLORATION_TEST_DIRS})
    get_filename_component(module ${test_dir} NAME)
    if(NOT IS_DIRECTORY ${test_dir} OR module STREQUAL "ros")
      continue()
    endif()
    file(GLOB module_test_sources CONFIGURE_DEPENDS ${test_dir}/*.cpp)
    if(NOT module_test_sources)
      continue()
    endif()
    add_executable(test_${module} ${module_test_sources})
    target_include_directories(test_${module} SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS}
                               ${BULLET_INCLUDE_DIRS})
    target_link_libraries(test_${module} PRIVATE haptic_exploration_core haptic_exploration_sim
                          GTest::gtest GTest::gtest_main ${OCTOMAP_LIBRARIES} ${OpenCV_LIBS}
                          yaml-cpp ${BULLET_LIBRARIES})
    target_link_libraries(test_${module} PRIVATE haptic_exploration_tools_common)
    target_compile_definitions(test_${module} PRIVATE
        HAPTIC_EXPLORATION_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    haptic_exploration_set_warnings(test_${module})
    set_target_properties(test_${module} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test)
    gtest_discover_tests(test_${module} DISCOVERY_MODE PRE_TEST
                         WORKING_DIRECTORY ${CMAKE_BINARY_DIR} PROPERTIES TIMEOUT 600)
  endforeach()
endif()

# ---- benchmarks: one program per bench/*.cpp -----------------------------------------------------
if(HAPTIC_EXPLORATION_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  find_package(Boost REQUIRED)
  file(GLOB HAPTIC_EXPLORATION_BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cpp)
  foreach(bench_source ${HAPTIC_EXPLORATION_BENCH_SOURCES})
    get_filename_component(bench_name ${bench_source} NAME_WE)
    add_executable(${bench_name} ${bench_source})
    target_include_directories(${bench_name} SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS}
                               ${BULLET_INCLUDE_DIRS})
    target_link_libraries(${bench_name} PRIVATE haptic_exploration_core haptic_exploration_sim
                          benchmark::benchmark Boost::headers ${OCTOMAP_LIBRARIES} ${OpenCV_LIBS}
                          yaml-cpp ${BULLET_LIBRARIES})
    haptic_exploration_set_warnings(${bench_name})
    set_target_properties(${bench_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  endforeach()
endif()

# ---- ROS nodes and nodelets (only with catkin) ---------------------------------------------------
if(catkin_FOUND AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/nodes/CMakeLists.txt)
  add_subdirectory(nodes)
endif()

# ---- install -------------------------------------------------------------------------------------
if(catkin_FOUND)
  install(TARGETS haptic_exploration_core haptic_exploration_sim
          ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
          LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
          RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
  install(DIRECTORY include/haptic_exploration/
          DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
  if(HAPTIC_EXPLORATION_TOOLS)
    install(TARGETS ${HAPTIC_EXPLORATION_TOOLS} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  endif()
  foreach(share_dir launch config rviz worlds data)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${share_dir})
      install(DIRECTORY ${share_dir} DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
    endif()
  endforeach()
else()
  include(CMakePackageConfigHelpers)
  set(config_install_dir ${CMAKE_INSTALL_LIBDIR}/cmake/haptic_exploration)
  install(TARGETS haptic_exploration_core haptic_exploration_sim
          EXPORT haptic_exploration-targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY include/haptic_exploration DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  if(HAPTIC_EXPLORATION_TOOLS)
    install(TARGETS ${HAPTIC_EXPLORATION_TOOLS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
  foreach(share_dir config worlds data)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${share_dir})
      install(DIRECTORY ${share_dir} DESTINATION ${CMAKE_INSTALL_DATADIR}/haptic_exploration)
    endif()
  endforeach()
  install(EXPORT haptic_exploration-targets NAMESPACE haptic_exploration::
          DESTINATION ${config_install_dir})
  configure_package_config_file(cmake/haptic_exploration-config.cmake.in
      ${CMAKE_CURRENT_BINARY_DIR}/haptic_exploration-config.cmake
      INSTALL_DESTINATION ${config_install_dir})
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/haptic_exploration-config-version.cmake
      COMPATIBILITY SameMajorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/haptic_exploration-config.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/haptic_exploration-config-version.cmake
          DESTINATION ${config_install_dir})
endif()
