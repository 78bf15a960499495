# Solver layer (paper §III-B): box-QP, shooting problem, Box-FDDP. Header-only code: these tests
# need Eigen and GTest alone.

cfmpc_add_test(cfmpc_solver_box_qp_test box_qp_test.cpp)
cfmpc_add_test(cfmpc_solver_problem_test shooting_problem_test.cpp)
cfmpc_add_test(cfmpc_solver_box_fddp_test
  box_fddp_lqr_test.cpp
  box_fddp_pendulum_test.cpp
  box_fddp_weakness_test.cpp)

# Real-time discipline, proven two ways: every malloc (operator new ends there) counted between markers, and
# Eigen's own check (EIGEN_RUNTIME_NO_MALLOC with assertions forced on, see the source).
# The counting one interposes malloc, which no sanitizer runtime tolerates.
if(CFMPC_CAN_COUNT_ALLOCATIONS)
  cfmpc_add_test(cfmpc_solver_no_allocation_test no_allocation_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/count_allocations.cpp
    LABELS allocation)
endif()
cfmpc_add_test(cfmpc_solver_eigen_no_malloc_test eigen_no_malloc_test.cpp)
target_compile_definitions(cfmpc_solver_eigen_no_malloc_test PRIVATE EIGEN_RUNTIME_NO_MALLOC)

# The LWR benchmark OCP (benchmarks/benchmark_ocp.hpp), issue 4 (e).
cfmpc_add_test(test_solver_lwr box_fddp_lwr_test.cpp)
target_include_directories(test_solver_lwr PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks)

# The backward pass's Euler-structured products against the dense ones (issue 6's speed pass).
cfmpc_add_test(test_solver_euler_structure euler_structure_test.cpp)
target_include_directories(test_solver_euler_structure PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks)
