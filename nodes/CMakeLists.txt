# ROS glue: a small conversion/parameter library, one nodelet a .cpp in one plugin library, and
# one standalone executable per nodelet (the same generic main, loading its nodelet in-process).
# Included from the top level only when catkin is found.

set(HAPTIC_EXPLORATION_ROS_DEPS ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)

add_library(haptic_exploration_ros conversions.cpp image_conversions.cpp parameters.cpp)
target_include_directories(haptic_exploration_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(haptic_exploration_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS}
                           ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
target_link_libraries(haptic_exploration_ros PUBLIC haptic_exploration_core ${catkin_LIBRARIES})
add_dependencies(haptic_exploration_ros ${HAPTIC_EXPLORATION_ROS_DEPS})
haptic_exploration_set_warnings(haptic_exploration_ros)

# name -> nodelet class; each node source defines class haptic_exploration::nodes::<Class>.
set(HAPTIC_EXPLORATION_NODES)
file(GLOB HAPTIC_EXPLORATION_NODE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_nodelet.cpp)
if(HAPTIC_EXPLORATION_NODE_SOURCES)
  add_library(haptic_exploration_nodelets ${HAPTIC_EXPLORATION_NODE_SOURCES})
  target_link_libraries(haptic_exploration_nodelets PRIVATE haptic_exploration_ros
                        haptic_exploration_core haptic_exploration_sim ${catkin_LIBRARIES})
  add_dependencies(haptic_exploration_nodelets ${HAPTIC_EXPLORATION_ROS_DEPS})
  haptic_exploration_set_warnings(haptic_exploration_nodelets)
  install(TARGETS haptic_exploration_nodelets
          ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
          LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
  foreach(source ${HAPTIC_EXPLORATION_NODE_SOURCES})
    get_filename_component(stem ${source} NAME_WE)
    string(REGEX REPLACE "_nodelet$" "" node ${stem})
    # elevation_mapper -> ElevationMapper
    string(REPLACE "_" ";" words ${node})
    set(class "")
    foreach(word ${words})
      string(SUBSTRING ${word} 0 1 first)
      string(TOUPPER ${first} first)
      string(SUBSTRING ${word} 1 -1 rest)
      string(APPEND class ${first}${rest})
    endforeach()
    add_executable(${node} standalone_main.cpp)
    target_compile_definitions(${node} PRIVATE
        HAPTIC_EXPLORATION_NODELET_TYPE="haptic_exploration/${class}"
        HAPTIC_EXPLORATION_NODE_NAME="${node}")
    target_include_directories(${node} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
    target_link_libraries(${node} PRIVATE ${catkin_LIBRARIES})
    haptic_exploration_set_warnings(${node})
    set_target_properties(${node} PROPERTIES
        RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
    install(TARGETS ${node} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
    list(APPEND HAPTIC_EXPLORATION_NODES ${node})
  endforeach()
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
  endmacro()

  # Unit tests without a ROS master: one program, gtest_main.
  catkin_add_gtest(test_ros_units ${ros_test_dir}/conversions_test.cpp
                   ${ros_test_dir}/image_conversions_test.cpp ${ros_test_dir}/parameters_test.cpp)
  target_link_libraries(test_ros_units GTest::gtest_main)
  haptic_exploration_ros_test(test_ros_units)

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
endif()
