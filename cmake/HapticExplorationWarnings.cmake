# Warnings are the project's own business: set them PRIVATE on each target, never on consumers.
# HAPTIC_EXPLORATION_WERROR=ON (CI) turns them into errors.
function(haptic_exploration_set_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
    if(HAPTIC_EXPLORATION_WERROR)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
  endif()
endfunction()
