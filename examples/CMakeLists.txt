# cfmpc_add_example(NUMBER_NAME): examples/NUMBER_NAME.cpp -> cfmpc_example_NUMBER_NAME, run by ctest.
function(cfmpc_add_example name)
  add_executable(cfmpc_example_${name} ${name}.cpp)
  target_link_libraries(cfmpc_example_${name} PRIVATE cfmpc::cfmpc)
  target_compile_definitions(cfmpc_example_${name} PRIVATE CFMPC_MODEL_DIR="${CFMPC_SOURCE_MODEL_DIR}")
  target_compile_options(cfmpc_example_${name} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
  set_target_properties(cfmpc_example_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples)
  if(CFMPC_BUILD_TESTS)
    add_test(NAME Example_${name} COMMAND cfmpc_example_${name})
    # Passes on exit code 0; a PASS_REGULAR_EXPRESSION would make ctest ignore the exit code.
    set_tests_properties(Example_${name} PROPERTIES LABELS example TIMEOUT 60 FAIL_REGULAR_EXPRESSION "nan|inf")
  endif()
endfunction()

cfmpc_add_example(01_dynamics)

# Configured in code: the controller library alone (cfmpc::cfmpc).
cfmpc_add_example(02_mpc_loop)

# Its settings from a scenario file: the scenario layer too.
cfmpc_add_example(03_real_time_runner)
target_link_libraries(cfmpc_example_03_real_time_runner PRIVATE cfmpc::scenario)
target_compile_definitions(cfmpc_example_03_real_time_runner PRIVATE CFMPC_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")

# A robot's 1 kHz loop on its own sensors, against a robot interface; simulated_robot.cpp is the
# stand-in driver (the simulator with noisy sensors) that a lab replaces with its robot's.
cfmpc_add_example(04_robot_loop)
target_sources(cfmpc_example_04_robot_loop PRIVATE simulated_robot.cpp)
