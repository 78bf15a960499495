cfmpc_add_test(test_ocp_contact_dynamics_action test_contact_dynamics_action.cpp)
cfmpc_add_test(test_ocp_costs test_costs.cpp)

# Counts heap allocations by interposing malloc, which needs glibc and no sanitizer runtime.
if(CFMPC_CAN_COUNT_ALLOCATIONS)
  cfmpc_add_test(test_ocp_cost_allocation test_cost_allocation.cpp ${PROJECT_SOURCE_DIR}/tests/support/count_allocations.cpp
    LABELS allocation)
endif()
cfmpc_add_test(test_ocp_spring_contact test_spring_contact.cpp)
