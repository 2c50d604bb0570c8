# The fuzz harnesses (one LLVMFuzzerTestOneInput each, docs/reliability.md):
# - with the unit tests, every harness is linked with replay_main.cpp into fuzz_replay_<name>,
#   and ctest replays its seed corpus corpus/<name>/ (any compiler; regression tests);
# - with HAPTIC_EXPLORATION_BUILD_FUZZERS (clang only; scripts/fuzz.sh), into the libFuzzer
#   program fuzz_<name>.
set(haptic_exploration_fuzz_harnesses
    map_file haptic_file terrain_state world_yaml replay_csv depth_cloud bumper_reading)

if(HAPTIC_EXPLORATION_BUILD_TESTS AND (CATKIN_ENABLE_TESTING OR NOT catkin_FOUND))
  foreach(name ${haptic_exploration_fuzz_harnesses})
    add_executable(fuzz_replay_${name} ${name}.cpp replay_main.cpp)
    target_link_libraries(fuzz_replay_${name} PRIVATE haptic_exploration_core ZLIB::ZLIB)
    haptic_exploration_set_warnings(fuzz_replay_${name})
    set_target_properties(fuzz_replay_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                          ${CMAKE_BINARY_DIR}/test/fuzz)
    add_test(NAME fuzz_corpus.${name}
             COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_corpus.${name} PROPERTIES TIMEOUT 60)
  endforeach()
endif()

if(HAPTIC_EXPLORATION_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HAPTIC_EXPLORATION_BUILD_FUZZERS needs clang (libFuzzer)")
  endif()
  foreach(name ${haptic_exploration_fuzz_harnesses})
    add_executable(fuzz_${name} ${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE haptic_exploration_core ZLIB::ZLIB)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                          ${CMAKE_BINARY_DIR}/fuzz)
  endforeach()
endif()
