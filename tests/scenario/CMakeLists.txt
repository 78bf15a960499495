# The paper's §IV figures from the scenario files (shortened by overrides, through real contacts),
# and the scenario loader's error messages.
cfmpc_add_test(test_scenario_figures test_scenario_figures.cpp LIBS cfmpc::scenario)
target_compile_definitions(test_scenario_figures PRIVATE CFMPC_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/examples/scenarios")
cfmpc_add_test(test_scenario_loader test_scenario_loader.cpp LIBS cfmpc::scenario)
target_compile_definitions(test_scenario_loader PRIVATE CFMPC_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/examples/scenarios")

# The binary end to end: a bad override must fail with the message, a short run must succeed.
add_test(NAME ScenarioBinary.RejectsUnknownOverride
         COMMAND cfmpc_scenario ${PROJECT_SOURCE_DIR}/examples/scenarios/obstacle.yaml --no-plots
                 --out ${CMAKE_CURRENT_BINARY_DIR}/out_bad --set controller.barier.weight=1)
set_tests_properties(ScenarioBinary.RejectsUnknownOverride PROPERTIES WILL_FAIL TRUE)
add_test(NAME ScenarioBinary.ShortRunWritesItsFiles
         COMMAND ${CMAKE_COMMAND} -DRUNNER=$<TARGET_FILE:cfmpc_scenario>
                 -DSCENARIO=${PROJECT_SOURCE_DIR}/examples/scenarios/obstacle.yaml
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/out_short -P ${CMAKE_CURRENT_SOURCE_DIR}/run_binary_test.cmake)
# 6000 MPC updates: a few seconds in Release, minutes under the sanitizers' instrumentation.
set_tests_properties(ScenarioBinary.ShortRunWritesItsFiles PROPERTIES TIMEOUT 400)
# A bad file: exit code 1 and the loader's message (not a crash, not a run).
add_test(NAME ScenarioBinary.BadFileExitsWithTheMessage
         COMMAND ${CMAKE_COMMAND} -DRUNNER=$<TARGET_FILE:cfmpc_scenario>
                 -DSCENARIO=${PROJECT_SOURCE_DIR}/examples/scenarios/obstacle.yaml -DOUT=${CMAKE_CURRENT_BINARY_DIR}/out_bad_file
                 "-DFROM=material: {stiffness: 1.0e4" "-DTO=material: {stiffness: -100"
                 "-DEXPECTED=key 'world.obstacles.0.material.stiffness': expected a finite number > 0 N/m, or mujoco_default, got '-100'"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_bad_file_test.cmake)

# The soak, a long closed loop that must stay sound (no NaN, only good statuses, bounded press
# forces and memory): hybrid.yaml with random human presses, a simulated minute here; the full run is
# `cfmpc_soak --minutes 10 --seed 1` (docs/notes/soak.md).
cfmpc_add_test(test_scenario_soak test_soak.cpp LIBS cfmpc::scenario LABELS soak)
target_compile_definitions(test_scenario_soak PRIVATE CFMPC_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/examples/scenarios")
add_executable(cfmpc_soak soak_main.cpp)
target_link_libraries(cfmpc_soak PRIVATE cfmpc::scenario)
target_include_directories(cfmpc_soak PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(cfmpc_soak PRIVATE CFMPC_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/examples/scenarios")
target_compile_options(cfmpc_soak PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)

# The same figures on the MuJoCo plant, where cfmpc is built with it (label mujoco).
if(CFMPC_HAVE_MUJOCO)
  cfmpc_add_test(test_scenario_figures_mujoco test_scenario_figures_mujoco.cpp LIBS cfmpc::scenario LABELS mujoco)
  target_compile_definitions(test_scenario_figures_mujoco PRIVATE CFMPC_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/examples/scenarios")
endif()

# The load-data determination on the built-in plant: its samples, what they identify, its errors.
cfmpc_add_test(test_scenario_gravity_calibration test_gravity_calibration.cpp LIBS cfmpc::scenario)
target_compile_definitions(test_scenario_gravity_calibration PRIVATE CFMPC_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/examples/scenarios")
