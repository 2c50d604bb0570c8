cmake_minimum_required(VERSION 3.16)

# The version is written once, in package.xml; CMake, the library and the installed CMake
# package read it from there.
file(READ "${CMAKE_CURRENT_SOURCE_DIR}/package.xml" haptic_exploration_package_xml)
string(REGEX MATCH "<version>([0-9]+\\.[0-9]+\\.[0-9]+)</version>" _ "${haptic_exploration_package_xml}")
if(NOT CMAKE_MATCH_1)
  message(FATAL_ERROR "package.xml: no <version>MAJOR.MINOR.PATCH</version>")
endif()
project(haptic_exploration VERSION ${CMAKE_MATCH_1} LANGUAGES CXX)

# One CMakeLists for two worlds: with catkin found, the package also builds its ROS nodes and
# exports the core through catkin_package; without it (-DCMAKE_DISABLE_FIND_PACKAGE_catkin=ON or
# no ROS installed) it is a plain CMake project that installs a relocatable CMake package.
#
# Libraries (docs/architecture.md):
#   core        common, map, haptic, learning, planning, exploration, world   Eigen OpenCV OctoMap yaml-cpp
#   evaluation  mission recorder, report.json, figures                       core nlohmann-json
#   sim         Bullet hexapod world, simulated RGB-D camera                   core Bullet
#   tools_common, test_support: what the tools and the tests share (not installed)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# A build type is chosen only when this is the top-level project: inside a catkin workspace the
# workspace decides.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR AND NOT CMAKE_BUILD_TYPE
   AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_SHARED_LIBS "Build the libraries as shared libraries" ON)
option(HAPTIC_EXPLORATION_BUILD_SIM "Build the Bullet simulator (haptic_exploration::sim)" ON)
option(HAPTIC_EXPLORATION_BUILD_TOOLS "Build the command-line tools (needs the simulator)" ON)
option(HAPTIC_EXPLORATION_BUILD_TESTS "Build the GoogleTest unit tests" ON)
option(HAPTIC_EXPLORATION_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(HAPTIC_EXPLORATION_SANITIZE "Build everything with AddressSanitizer and UBSan" OFF)
option(HAPTIC_EXPLORATION_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(HAPTIC_EXPLORATION_BUILD_FUZZERS "Build the libFuzzer harnesses of test/fuzz (clang)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(HapticExplorationWarnings)
include(GNUInstallDirs)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

if(HAPTIC_EXPLORATION_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Installed programs and libraries find this package's libraries next to them.
if(NOT CMAKE_INSTALL_RPATH)
  set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()

if(HAPTIC_EXPLORATION_BUILD_TOOLS AND NOT HAPTIC_EXPLORATION_BUILD_SIM)
  message(FATAL_ERROR "HAPTIC_EXPLORATION_BUILD_TOOLS=ON needs HAPTIC_EXPLORATION_BUILD_SIM=ON "
                      "(the mission tool drives the simulator)")
endif()

# ---- dependencies --------------------------------------------------------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(octomap REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)  # CRC-32 of the map files
if(HAPTIC_EXPLORATION_BUILD_SIM)
  find_package(Bullet REQUIRED)
endif()

find_package(catkin QUIET)
set(HAPTIC_EXPLORATION_ROS_COMPONENTS
    roscpp nodelet pluginlib tf2 tf2_ros tf2_eigen tf2_msgs sensor_msgs nav_msgs geometry_msgs
    visualization_msgs std_msgs std_srvs rosgraph_msgs message_filters message_generation
    dynamic_reconfigure diagnostic_updater diagnostic_msgs map_msgs)

# The evaluation layer (reports) is needed by the tools, the tests and the ROS explorer; a
# core-only build leaves it out when nlohmann-json is missing.
if(HAPTIC_EXPLORATION_BUILD_TOOLS OR HAPTIC_EXPLORATION_BUILD_TESTS OR catkin_FOUND)
  find_package(nlohmann_json 3 REQUIRED)
else()
  find_package(nlohmann_json 3 QUIET)
endif()
set(HAPTIC_EXPLORATION_HAVE_EVALUATION ${nlohmann_json_FOUND})

set(HAPTIC_EXPLORATION_EXPORTED_LIBRARIES haptic_exploration_core)
if(HAPTIC_EXPLORATION_HAVE_EVALUATION)
  list(APPEND HAPTIC_EXPLORATION_EXPORTED_LIBRARIES haptic_exploration_evaluation)
endif()
if(HAPTIC_EXPLORATION_BUILD_SIM)
  list(APPEND HAPTIC_EXPLORATION_EXPORTED_LIBRARIES haptic_exploration_sim)
endif()

if(catkin_FOUND)
  find_package(catkin REQUIRED COMPONENTS ${HAPTIC_EXPLORATION_ROS_COMPONENTS})
  # The package's own messages (changed map tiles, explorer status) and services; generated
  # before catkin_package so their include dir is exported with it.
  add_message_files(DIRECTORY msg)
  add_service_files(DIRECTORY srv)
  generate_messages(DEPENDENCIES std_msgs)
  # Thresholds that may be tuned while a mission runs (t_trav, F_trav, I_thr, speeds).
  generate_dynamic_reconfigure_options(cfg/ElevationMapper.cfg cfg/Explorer.cfg)
  # CFG_EXTRAS: a package that depends on this one compiles as C++17 (Noetic's GCC 9 defaults
  # to C++14, and the public headers need 17).
  catkin_package(
    INCLUDE_DIRS include
    LIBRARIES ${HAPTIC_EXPLORATION_EXPORTED_LIBRARIES}
    CATKIN_DEPENDS roscpp nodelet tf2_ros tf2_msgs sensor_msgs nav_msgs geometry_msgs
                   visualization_msgs std_msgs std_srvs rosgraph_msgs message_runtime
                   dynamic_reconfigure diagnostic_updater diagnostic_msgs map_msgs
    DEPENDS EIGEN3
    CFG_EXTRAS haptic_exploration-extras.cmake)
endif()

# ---- core: common, map, haptic, learning, planning, exploration, robot, world (no ROS or Bullet) -
add_library(haptic_exploration_core
    src/version.cpp
    src/common/atomic_file.cpp
    src/common/depth_projection.cpp
    src/common/yaml_config.cpp
    src/map/depth_edge_filter.cpp
    src/map/elevation_map.cpp
    src/map/elevation_map_carving.cpp
    src/map/elevation_map_fusion.cpp
    src/map/elevation_map_io.cpp
    src/map/geometric_traversability.cpp
    src/map/obstacle_distance.cpp
    src/haptic/bumper_calibration.cpp
    src/haptic/haptic_map.cpp
    src/haptic/kalman_force_fuser.cpp
    src/learning/appearance_descriptor.cpp
    src/learning/column_panels.cpp
    src/learning/force_predictor.cpp
    src/learning/gaussian_process.cpp
    src/learning/incremental_posterior.cpp
    src/learning/sequential_replay.cpp
    src/learning/training_set.cpp
    src/learning/traversability.cpp
    src/planning/astar.cpp
    src/planning/dijkstra.cpp
    src/planning/path_follower.cpp
    src/robot/robot_description.cpp
    src/exploration/contact_settling.cpp
    src/exploration/exploration_strategy.cpp
    src/exploration/explorer.cpp
    src/exploration/frontier_strategy.cpp
    src/exploration/goal_clustering.cpp
    src/exploration/goal_commitment.cpp
    src/exploration/information_gain.cpp
    src/exploration/look_around.cpp
    src/exploration/reflex_handoff.cpp
    src/exploration/reflexes.cpp
    src/exploration/strategy_view.cpp
    src/exploration/terrain_model.cpp
    src/world/world_description.cpp
    src/world/world_limits.cpp
    src/world/world_loader.cpp)
add_library(haptic_exploration::core ALIAS haptic_exploration_core)
set_target_properties(haptic_exploration_core PROPERTIES EXPORT_NAME core
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_compile_features(haptic_exploration_core PUBLIC cxx_std_17)
target_include_directories(haptic_exploration_core PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The core's private headers shared between its modules (src/common/*.hpp).
target_include_directories(haptic_exploration_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# OctoMap, OpenCV and yaml-cpp stay behind the core's .cpp files: a consumer of the map and the
# GP inherits only Eigen.
target_include_directories(haptic_exploration_core SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(haptic_exploration_core
    PUBLIC Eigen3::Eigen
    PRIVATE ${OCTOMAP_LIBRARIES} ${OpenCV_LIBS} yaml-cpp ZLIB::ZLIB Threads::Threads)
set_source_files_properties(src/version.cpp PROPERTIES COMPILE_DEFINITIONS
    HAPTIC_EXPLORATION_VERSION="${PROJECT_VERSION}")
# Where loadWorld("<name>") finds worlds/<name>.yaml without an environment variable (only this
# file sees the paths, so moving the checkout recompiles one file).
set_source_files_properties(src/world/world_loader.cpp PROPERTIES COMPILE_DEFINITIONS
    "HAPTIC_EXPLORATION_SOURCE_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}\";HAPTIC_EXPLORATION_SHARE_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/haptic_exploration\"")
haptic_exploration_set_warnings(haptic_exploration_core)

# ---- evaluation: mission recorder, report.json, figures (no ROS, no Bullet) ---------------------
if(HAPTIC_EXPLORATION_HAVE_EVALUATION)
  add_library(haptic_exploration_evaluation
      src/evaluation/figures.cpp
      src/evaluation/mission_recorder.cpp
      src/evaluation/mission_report.cpp
      src/evaluation/output_files.cpp)
  add_library(haptic_exploration::evaluation ALIAS haptic_exploration_evaluation)
  set_target_properties(haptic_exploration_evaluation PROPERTIES EXPORT_NAME evaluation
                        VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  target_link_libraries(haptic_exploration_evaluation
      PUBLIC haptic_exploration_core
      PRIVATE ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
  haptic_exploration_set_warnings(haptic_exploration_evaluation)
endif()

# ---- sim: Bullet hexapod world (never ROS) -------------------------------------------------------
if(HAPTIC_EXPLORATION_BUILD_SIM)
  add_library(haptic_exploration_sim
      src/sim/bumper_servo.cpp
      src/sim/cloth.cpp
      src/sim/d435_noise.cpp
      src/sim/locomotion.cpp
      src/sim/mesh_primitives.cpp
      src/sim/mission_config.cpp
      src/sim/multibody_hexapod.cpp
      src/sim/rasterizer.cpp
      src/sim/rgbd_camera.cpp
      src/sim/scene_meshes.cpp
      src/sim/sensor_models.cpp
      src/sim/simulator.cpp
      src/sim/stalks.cpp
      src/sim/world_builder.cpp)
  add_library(haptic_exploration::sim ALIAS haptic_exploration_sim)
  set_target_properties(haptic_exploration_sim PROPERTIES EXPORT_NAME sim
                        VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  target_include_directories(haptic_exploration_sim SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
  target_link_libraries(haptic_exploration_sim
      PUBLIC haptic_exploration_core
      PRIVATE ${BULLET_LIBRARIES} ${OpenCV_LIBS})
  haptic_exploration_set_warnings(haptic_exploration_sim)
endif()

# ---- test support: synthetic scenes shared by the tests, the benchmarks and the map demo ---------
add_library(haptic_exploration_test_support INTERFACE)
target_include_directories(haptic_exploration_test_support INTERFACE
    ${CMAKE_CURRENT_SOURCE_DIR}/test/support)
target_link_libraries(haptic_exploration_test_support INTERFACE haptic_exploration_core)

# ---- tools --------------------------------------------------------------------------------------
if(HAPTIC_EXPLORATION_BUILD_TOOLS)
  # What the tools share: the one-process mission driver and argument parsing.
  add_library(haptic_exploration_tools_common STATIC
      tools/common/mission_cli.cpp
      tools/common/mission_config.cpp
      tools/common/mission_runner.cpp
      tools/common/tool_common.cpp)
  # Where defaultConfigPath() finds the package's config/ (source tree, then installed share).
  set_source_files_properties(tools/common/mission_config.cpp PROPERTIES COMPILE_DEFINITIONS
      "HAPTIC_EXPLORATION_SOURCE_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}\";HAPTIC_EXPLORATION_SHARE_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/haptic_exploration\"")
  set_target_properties(haptic_exploration_tools_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(haptic_exploration_tools_common PUBLIC
      ${CMAKE_CURRENT_SOURCE_DIR}/tools)
  target_link_libraries(haptic_exploration_tools_common PUBLIC haptic_exploration_core
                        haptic_exploration_evaluation haptic_exploration_sim)
  haptic_exploration_set_warnings(haptic_exploration_tools_common)

  macro(haptic_exploration_tool name)
    add_executable(${name} tools/${name}.cpp)
    target_link_libraries(${name} PRIVATE ${ARGN})
    haptic_exploration_set_warnings(${name})
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
    list(APPEND HAPTIC_EXPLORATION_TOOLS ${name})
  endmacro()
  haptic_exploration_tool(haptic_exploration_mission haptic_exploration_tools_common)
  haptic_exploration_tool(haptic_exploration_replay haptic_exploration_tools_common)
  haptic_exploration_tool(haptic_exploration_map_demo haptic_exploration_core
                          haptic_exploration_test_support ${OpenCV_LIBS})
endif()

# ---- unit tests: one gtest program per module, linking only what the module needs --------------
# In a catkin workspace they follow CATKIN_ENABLE_TESTING, like the package's rostests.
if(HAPTIC_EXPLORATION_BUILD_TESTS AND (CATKIN_ENABLE_TESTING OR NOT catkin_FOUND))
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  macro(haptic_exploration_unit_test module)
    cmake_parse_arguments(arg "" "" "SOURCES;LIBRARIES" ${ARGN})
    add_executable(test_${module} ${arg_SOURCES})
    target_link_libraries(test_${module} PRIVATE ${arg_LIBRARIES} GTest::gtest GTest::gtest_main)
    target_compile_definitions(test_${module} PRIVATE
        HAPTIC_EXPLORATION_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    haptic_exploration_set_warnings(test_${module})
    set_target_properties(test_${module} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                          ${CMAKE_BINARY_DIR}/test)
    gtest_discover_tests(test_${module} DISCOVERY_MODE PRE_TEST
                         WORKING_DIRECTORY ${CMAKE_BINARY_DIR} PROPERTIES TIMEOUT 600)
  endmacro()
  haptic_exploration_unit_test(common
      SOURCES test/common/cell_index_test.cpp test/common/grid_layer_test.cpp
              test/common/version_test.cpp test/common/atomic_file_test.cpp
              test/common/yaml_config_test.cpp test/common/depth_projection_test.cpp
      LIBRARIES haptic_exploration_core)
  # The program scripts/kill_loop_test.py kills while it saves (a test tool, not installed).
  add_executable(save_kill_driver test/common/save_kill_driver.cpp)
  target_link_libraries(save_kill_driver PRIVATE haptic_exploration_core)
  haptic_exploration_set_warnings(save_kill_driver)
  set_target_properties(save_kill_driver PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                        ${CMAKE_BINARY_DIR}/test)
  haptic_exploration_unit_test(map
      SOURCES test/map/elevation_map_test.cpp test/map/geometric_traversability_test.cpp
              test/map/depth_edge_filter_test.cpp
              test/map/obstacle_distance_test.cpp test/map/quadtree_test.cpp
      LIBRARIES haptic_exploration_core haptic_exploration_test_support)
  # Its noisy frames are the simulated camera's D435 model (test_support/d435_noise.hpp).
  if(HAPTIC_EXPLORATION_BUILD_SIM)
    target_sources(test_map PRIVATE test/map/elevation_map_fusion_test.cpp
                                    test/map/depth_edge_filter_noise_test.cpp)
    target_link_libraries(test_map PRIVATE haptic_exploration_sim)
  endif()
  haptic_exploration_unit_test(haptic
      SOURCES test/haptic/bumper_calibration_test.cpp test/haptic/haptic_map_test.cpp
              test/haptic/kalman_force_fuser_test.cpp
      LIBRARIES haptic_exploration_core)
  haptic_exploration_unit_test(learning
      SOURCES test/learning/appearance_descriptor_test.cpp test/learning/force_predictor_test.cpp
              test/learning/gaussian_process_test.cpp test/learning/repeated_inputs_test.cpp
              test/learning/sequential_replay_test.cpp
              test/learning/training_set_test.cpp test/learning/traversability_test.cpp
      LIBRARIES haptic_exploration_core ${OpenCV_LIBS})
  haptic_exploration_unit_test(planning
      SOURCES test/planning/astar_test.cpp test/planning/bucket_queue_test.cpp
              test/planning/dijkstra_test.cpp test/planning/movingai_test.cpp
              test/planning/path_follower_test.cpp
      LIBRARIES haptic_exploration_core haptic_exploration_test_support)
  haptic_exploration_unit_test(exploration
      SOURCES test/exploration/contact_settling_test.cpp
              test/exploration/exploration_strategy_test.cpp test/exploration/explorer_test.cpp
              test/exploration/frontier_strategy_test.cpp
              test/exploration/goal_clustering_test.cpp test/exploration/goal_commitment_test.cpp
              test/exploration/information_gain_test.cpp test/exploration/look_around_test.cpp
              test/exploration/reflex_handoff_test.cpp test/exploration/reflexes_test.cpp
              test/exploration/strategy_view_test.cpp test/exploration/terrain_model_test.cpp
      LIBRARIES haptic_exploration_core haptic_exploration_test_support)
  haptic_exploration_unit_test(robot
      SOURCES test/robot/robot_description_test.cpp
      LIBRARIES haptic_exploration_core)
  haptic_exploration_unit_test(world
      SOURCES test/world/world_loader_test.cpp
      LIBRARIES haptic_exploration_core)
  haptic_exploration_unit_test(evaluation
      SOURCES test/evaluation/mission_recorder_test.cpp
      LIBRARIES haptic_exploration_evaluation haptic_exploration_test_support
                nlohmann_json::nlohmann_json)
  if(HAPTIC_EXPLORATION_BUILD_SIM)
    haptic_exploration_unit_test(sim
        SOURCES test/sim/bumper_contact_test.cpp test/sim/camera_rasterizer_test.cpp
                test/sim/camera_rgbd_camera_test.cpp test/sim/cloth_sleep_test.cpp
                test/sim/hexapod_simulator_test.cpp
                test/sim/outdoor_push_test.cpp test/sim/sensor_models_test.cpp
                test/sim/stalk_parking_test.cpp test/sim/stalks_test.cpp
                test/sim/world_builder_test.cpp
        LIBRARIES haptic_exploration_sim)
    # The sim's private, Bullet-free model headers (sensor_models.hpp, stalks.hpp).
    target_include_directories(test_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/sim)
  endif()
  if(HAPTIC_EXPLORATION_BUILD_TOOLS)
    haptic_exploration_unit_test(tools
        SOURCES test/tools/command_line_test.cpp test/tools/mission_config_test.cpp
                test/tools/mission_runner_test.cpp
        LIBRARIES haptic_exploration_tools_common nlohmann_json::nlohmann_json)
    # The tool itself, for the exit-code tests (built before the tests that run it).
    add_dependencies(test_tools haptic_exploration_mission haptic_exploration_replay
                     haptic_exploration_map_demo)
    target_compile_definitions(test_tools PRIVATE
        HAPTIC_EXPLORATION_MISSION_TOOL="$<TARGET_FILE:haptic_exploration_mission>"
        HAPTIC_EXPLORATION_REPLAY_TOOL="$<TARGET_FILE:haptic_exploration_replay>"
        HAPTIC_EXPLORATION_MAP_DEMO_TOOL="$<TARGET_FILE:haptic_exploration_map_demo>")
  endif()
  # scripts/evaluate.py's metrics and tables (standard library only).
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME haptic_exploration_evaluate_script
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/scripts/evaluate_test.py)
  endif()
endif()

# ---- fuzz harnesses: corpus replays with the unit tests, libFuzzer programs (test/fuzz) -------
if((HAPTIC_EXPLORATION_BUILD_TESTS AND (CATKIN_ENABLE_TESTING OR NOT catkin_FOUND))
   OR HAPTIC_EXPLORATION_BUILD_FUZZERS)
  add_subdirectory(test/fuzz)
endif()

# ---- benchmarks, each beside its anchor ----------------------------------------------------------
# In a catkin workspace Google Benchmark is a test dependency: built only with testing on.
if(HAPTIC_EXPLORATION_BUILD_BENCH AND (CATKIN_ENABLE_TESTING OR NOT catkin_FOUND))
  find_package(benchmark REQUIRED)
  find_package(Boost REQUIRED)
  macro(haptic_exploration_bench name)
    add_executable(${name} bench/${name}.cpp)
    target_link_libraries(${name} PRIVATE benchmark::benchmark ${ARGN})
    haptic_exploration_set_warnings(${name})
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  endmacro()
  # The planner instantiated inside a shared library as well (a nodelet's case).
  add_library(astar_bench_plugin SHARED bench/astar_bench_plugin.cpp)
  target_link_libraries(astar_bench_plugin PRIVATE haptic_exploration_core)
  haptic_exploration_set_warnings(astar_bench_plugin)
  set_target_properties(astar_bench_plugin PROPERTIES LIBRARY_OUTPUT_DIRECTORY
                                                      ${CMAKE_BINARY_DIR}/bench)
  haptic_exploration_bench(astar_bench haptic_exploration_core astar_bench_plugin Boost::headers
                           ${OpenCV_LIBS})
  haptic_exploration_bench(movingai_bench haptic_exploration_core haptic_exploration_test_support
                           Boost::headers)
  target_compile_definitions(movingai_bench PRIVATE
      HAPTIC_EXPLORATION_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  haptic_exploration_bench(gp_vs_sklearn haptic_exploration_core)
  haptic_exploration_bench(haptic_fusion haptic_exploration_core)
  haptic_exploration_bench(information_gain_bench haptic_exploration_core
                           haptic_exploration_test_support)
  if(HAPTIC_EXPLORATION_BUILD_SIM)
    # Its noisy frames are the simulated camera's D435 model.
    haptic_exploration_bench(map_bench haptic_exploration_core haptic_exploration_test_support
                             haptic_exploration_sim ${OCTOMAP_LIBRARIES})
    target_include_directories(map_bench SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
    haptic_exploration_bench(camera_bench haptic_exploration_sim ${BULLET_LIBRARIES})
    target_include_directories(camera_bench SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
    haptic_exploration_bench(sim_bench haptic_exploration_sim)
  endif()
endif()

# ---- ROS nodes and nodelets (only with catkin) ---------------------------------------------------
if(catkin_FOUND)
  add_subdirectory(nodes)
endif()

# ---- install -------------------------------------------------------------------------------------
if(catkin_FOUND)
  install(TARGETS ${HAPTIC_EXPLORATION_EXPORTED_LIBRARIES}
          ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
          LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
          RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
  install(DIRECTORY include/haptic_exploration/
          DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
  if(HAPTIC_EXPLORATION_TOOLS)
    install(TARGETS ${HAPTIC_EXPLORATION_TOOLS} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  endif()
  foreach(share_dir launch config rviz worlds data)
    install(DIRECTORY ${share_dir} DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
  endforeach()
else()
  include(CMakePackageConfigHelpers)
  set(config_install_dir ${CMAKE_INSTALL_LIBDIR}/cmake/haptic_exploration)
  install(TARGETS ${HAPTIC_EXPLORATION_EXPORTED_LIBRARIES}
          EXPORT haptic_exploration-targets
          ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
          LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
          RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
  install(DIRECTORY include/haptic_exploration DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
  if(HAPTIC_EXPLORATION_TOOLS)
    install(TARGETS ${HAPTIC_EXPLORATION_TOOLS} RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
  endif()
  foreach(share_dir config worlds data)
    install(DIRECTORY ${share_dir} DESTINATION "${CMAKE_INSTALL_DATADIR}/haptic_exploration")
  endforeach()
  install(EXPORT haptic_exploration-targets NAMESPACE haptic_exploration::
          DESTINATION "${config_install_dir}")
  set(HAPTIC_EXPLORATION_CONFIG_HAS_SIM ${HAPTIC_EXPLORATION_BUILD_SIM})
  configure_package_config_file(cmake/haptic_exploration-config.cmake.in
      ${CMAKE_CURRENT_BINARY_DIR}/haptic_exploration-config.cmake
      INSTALL_DESTINATION "${config_install_dir}")
  write_basic_package_version_file(
      ${CMAKE_CURRENT_BINARY_DIR}/haptic_exploration-config-version.cmake
      COMPATIBILITY SameMajorVersion)
  #catkin_lint: ignore_once missing_file
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/haptic_exploration-config.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/haptic_exploration-config-version.cmake
          DESTINATION "${config_install_dir}")
endif()
