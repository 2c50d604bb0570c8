# ROS glue: a small conversion/parameter library, one nodelet a .cpp in two plugin libraries
# (the robot stack; the simulator), and one standalone executable per nodelet (the same generic
# main, loading its nodelet in-process). Included from the top level only when catkin is found.

set(HAPTIC_EXPLORATION_ROS_DEPS ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)

set(ros_sources camera_input.cpp conversions.cpp image_conversions.cpp occupancy_grid_publisher.cpp
                parameters.cpp map_tiles.cpp ros_time_timer.cpp
                tile_publisher.cpp map_view.cpp)
add_library(haptic_exploration_ros ${ros_sources})
target_include_directories(haptic_exploration_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(haptic_exploration_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS}
                           ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
target_link_libraries(haptic_exploration_ros PUBLIC haptic_exploration_core ${catkin_LIBRARIES})
add_dependencies(haptic_exploration_ros ${HAPTIC_EXPLORATION_ROS_DEPS})
haptic_exploration_set_warnings(haptic_exploration_ros)

# Two plugin libraries (nodelet_plugins.xml): the robot stack links the core, the evaluation
# layer and ROS only (no Bullet: `ldd` shows none), the simulator nodelet is its own library.
# `rosrun haptic_exploration <name>` is the generic main loading that nodelet in-process.
set(HAPTIC_EXPLORATION_NODES)
macro(haptic_exploration_node name class)
  add_executable(${name} standalone_main.cpp)
  target_compile_definitions(${name} PRIVATE
      HAPTIC_EXPLORATION_NODELET_TYPE="haptic_exploration/${class}"
      HAPTIC_EXPLORATION_NODE_NAME="${name}")
  target_include_directories(${name} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${name} PRIVATE ${catkin_LIBRARIES})
  haptic_exploration_set_warnings(${name})
  set_target_properties(${name} PROPERTIES
      RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  list(APPEND HAPTIC_EXPLORATION_NODES ${name})
endmacro()

haptic_exploration_node(elevation_mapper ElevationMapper)
haptic_exploration_node(haptic_fuser HapticFuser)
haptic_exploration_node(force_learner ForceLearner)
haptic_exploration_node(explorer Explorer)
haptic_exploration_node(robot_frames RobotFrames)
add_library(haptic_exploration_robot_nodelets
    elevation_mapper_nodelet.cpp
    haptic_fuser_nodelet.cpp
    force_learner_nodelet.cpp
    explorer_nodelet.cpp
    mission_reporter.cpp
    robot_frames_nodelet.cpp)
# The explorer's mission report (report_dir:=) is the evaluation layer's recorder and report
# writer, so a ROS-launched mission leaves what haptic_exploration_mission leaves.
target_link_libraries(haptic_exploration_robot_nodelets PRIVATE haptic_exploration_ros
                      haptic_exploration_core haptic_exploration_evaluation ${catkin_LIBRARIES})
add_dependencies(haptic_exploration_robot_nodelets ${HAPTIC_EXPLORATION_ROS_DEPS})
haptic_exploration_set_warnings(haptic_exploration_robot_nodelets)
install(TARGETS haptic_exploration_robot_nodelets
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

if(HAPTIC_EXPLORATION_BUILD_SIM)
  haptic_exploration_node(hexapod_sim HexapodSim)
  add_library(haptic_exploration_sim_nodelets hexapod_sim_nodelet.cpp)
  target_link_libraries(haptic_exploration_sim_nodelets PRIVATE haptic_exploration_ros
                        haptic_exploration_sim ${catkin_LIBRARIES})
  add_dependencies(haptic_exploration_sim_nodelets ${HAPTIC_EXPLORATION_ROS_DEPS})
  haptic_exploration_set_warnings(haptic_exploration_sim_nodelets)
  install(TARGETS haptic_exploration_sim_nodelets
          ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
          LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
endif()

install(TARGETS haptic_exploration_ros
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(FILES ${PROJECT_SOURCE_DIR}/nodelet_plugins.xml
        DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ---- tests: gtests and rostests from test/ros, run by ctest in the workspace ---------------------
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  set(ros_test_dir ${PROJECT_SOURCE_DIR}/test/ros)
  # catkin's test targets are EXCLUDE_FROM_ALL (built by `make tests`); build them with the
  # package so a plain build + ctest runs them.
  macro(haptic_exploration_ros_test target)
    target_link_libraries(${target} haptic_exploration_ros haptic_exploration_core
                          haptic_exploration_sim ${catkin_LIBRARIES})
    target_compile_definitions(${target} PRIVATE
        HAPTIC_EXPLORATION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    haptic_exploration_set_warnings(${target})
    set_target_properties(${target} PROPERTIES EXCLUDE_FROM_ALL OFF)
    # Compiled after this package's message headers: a changed .msg must rebuild the tests, or a
    # test subscribes with the old md5sum and the node drops its connection.
    add_dependencies(${target} ${HAPTIC_EXPLORATION_ROS_DEPS})
  endmacro()

  # Unit tests without a ROS master: one program, gtest_main.
  catkin_add_gtest(test_ros_units ${ros_test_dir}/conversions_test.cpp
                   ${ros_test_dir}/image_conversions_test.cpp ${ros_test_dir}/parameters_test.cpp
                   ${ros_test_dir}/map_tiles_test.cpp
                   ${ros_test_dir}/occupancy_grid_publisher_test.cpp)
  target_link_libraries(test_ros_units GTest::gtest_main)
  haptic_exploration_ros_test(test_ros_units)

  # The robot stack runs on a robot: no Bullet and no simulator library in what it loads.
  add_test(NAME haptic_exploration_robot_stack_has_no_simulator
           COMMAND sh -c "ldd '$<TARGET_FILE:haptic_exploration_robot_nodelets>' > /dev/null && ! ldd '$<TARGET_FILE:haptic_exploration_robot_nodelets>' | grep -E -i 'bullet|haptic_exploration_sim'")

  # config/<node>.yaml generator (see test/ros/config_dump.cpp).
  add_executable(config_dump ${ros_test_dir}/config_dump.cpp)
  haptic_exploration_ros_test(config_dump)
  set_target_properties(config_dump PROPERTIES
      RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

  # rostest: each .test starts its own roscore; gtest nodes built here run inside it.
  file(GLOB ros_rostest_gtest_sources CONFIGURE_DEPENDS ${ros_test_dir}/rostest_*.cpp)
  foreach(source ${ros_rostest_gtest_sources})
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    target_include_directories(${name} SYSTEM PRIVATE ${GTEST_INCLUDE_DIRS})
    target_link_libraries(${name} ${GTEST_LIBRARIES})
    haptic_exploration_ros_test(${name})
    set_target_properties(${name} PROPERTIES
        RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  endforeach()
  file(GLOB ros_rostest_files CONFIGURE_DEPENDS ${ros_test_dir}/*.test)
  foreach(test_file ${ros_rostest_files})
    add_rostest(${test_file})
  endforeach()
  # A short simulated mission recorded, its bag replayed through replay.launch: the replayed
  # map must cover the live one's observed floor within 5 % (two launches, two masters).
  add_test(NAME haptic_exploration_record_replay
           COMMAND ${CATKIN_ENV} ${PYTHON_EXECUTABLE} ${ros_test_dir}/record_replay.py)
  set_tests_properties(haptic_exploration_record_replay PROPERTIES TIMEOUT 900)
endif()
