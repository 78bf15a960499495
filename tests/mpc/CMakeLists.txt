# Two of these tests count allocations through tests/support/count_allocations.cpp (malloc
# interposed); where that cannot work (sanitizers, see tests/CMakeLists.txt) they are compiled out.
cfmpc_add_counting_test(test_mpc_controller test_controller.cpp)

# The real-time runner; scripts/test-tsan.sh runs it under ThreadSanitizer. Where allocations cannot
# be counted (see tests/CMakeLists.txt) its allocation test is skipped; under a sanitizer, which slows
# the solve many times over, its closed-loop tests allow older solutions. Its closed loops run the
# scenario files (cfmpc::scenario).
cfmpc_add_counting_test(test_mpc_real_time_runner test_real_time_runner.cpp)
target_link_libraries(test_mpc_real_time_runner PRIVATE cfmpc::scenario)
target_compile_definitions(test_mpc_real_time_runner PRIVATE CFMPC_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/examples/scenarios")
if(CFMPC_SANITIZE)
  target_compile_definitions(test_mpc_real_time_runner PRIVATE CFMPC_SANITIZED)
endif()

# The real-time path: every Controller::update allocates nothing and throws nothing, by the malloc
# counter and by Eigen's own check (EIGEN_RUNTIME_NO_MALLOC; the source forces eigen_assert on, so
# the check is live in Release too). The Eigen one interposes nothing, so it runs under sanitizers as
# well.
if(CFMPC_CAN_COUNT_ALLOCATIONS)
  cfmpc_add_test(test_mpc_controller_real_time test_controller_real_time.cpp
    ${PROJECT_SOURCE_DIR}/tests/support/count_allocations.cpp LABELS allocation)
endif()
cfmpc_add_test(test_mpc_controller_eigen_no_malloc test_controller_eigen_no_malloc.cpp LABELS allocation)
target_compile_definitions(test_mpc_controller_eigen_no_malloc PRIVATE EIGEN_RUNTIME_NO_MALLOC)

# Runtime faults: each gets a status and a safe command, and the next good input recovers
# (docs/notes/faults.md).
cfmpc_add_test(test_mpc_controller_faults test_controller_faults.cpp)

# The online contact-stiffness estimate (rigid contacts, docs/notes/rigid-contacts.md).
cfmpc_add_test(test_mpc_contact_stiffness_estimator test_contact_stiffness_estimator.cpp)
