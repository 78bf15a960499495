cfmpc_add_test(test_sim_penetration test_penetration.cpp)
cfmpc_add_test(test_sim_rigid_body_plant test_rigid_body_plant.cpp)
cfmpc_add_test(test_sim_contact_feedback_channel test_contact_feedback_channel.cpp)
cfmpc_add_test(test_sim_simulator test_simulator.cpp)
cfmpc_add_test(test_sim_proprioceptive_feedback test_proprioceptive_feedback.cpp)

# Counts heap allocations by interposing malloc, which needs glibc and no sanitizer runtime.
if(CFMPC_CAN_COUNT_ALLOCATIONS)
  cfmpc_add_test(test_sim_simulator_allocation test_simulator_allocation.cpp ${PROJECT_SOURCE_DIR}/tests/support/count_allocations.cpp
    LABELS allocation)
endif()
