# Solver layer (paper §III-B): box-QP, shooting problem, Box-FDDP.

cfmpc_add_test(cfmpc_solver_box_qp_test test_box_qp.cpp)
cfmpc_add_test(cfmpc_solver_problem_test test_shooting_problem.cpp)
cfmpc_add_test(cfmpc_solver_box_fddp_test
  test_box_fddp_lqr.cpp
  test_box_fddp_pendulum.cpp
  test_box_fddp_weakness.cpp)

# Real-time discipline, proven two ways: every malloc (operator new ends there) counted between markers, and
# Eigen's own check (EIGEN_RUNTIME_NO_MALLOC with assertions forced on, see the source).
# The counting one interposes malloc, which no sanitizer runtime tolerates.
if(CFMPC_CAN_COUNT_ALLOCATIONS)
  cfmpc_add_test(cfmpc_solver_no_allocation_test test_box_fddp_allocation.cpp ${PROJECT_SOURCE_DIR}/tests/support/count_allocations.cpp
    LABELS allocation)
endif()
cfmpc_add_test(cfmpc_solver_eigen_no_malloc_test test_box_fddp_eigen_no_malloc.cpp)
target_compile_definitions(cfmpc_solver_eigen_no_malloc_test PRIVATE EIGEN_RUNTIME_NO_MALLOC)

# The LWR benchmark OCP (benchmarks/benchmark_ocp.hpp), issue 4 (e).
cfmpc_add_test(test_solver_lwr test_box_fddp_lwr.cpp)
target_include_directories(test_solver_lwr PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks)

# The backward pass's Euler-structured products against the dense ones (issue 6's speed pass).
cfmpc_add_test(test_solver_euler_structure test_box_fddp_euler_structure.cpp)
target_include_directories(test_solver_euler_structure PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks)
