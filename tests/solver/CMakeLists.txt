# Solver layer (paper §III-B): box-QP, Box-FDDP, the warm start.

cfmpc_add_test(test_solver_box_qp test_box_qp.cpp)
cfmpc_add_test(test_solver_warm_start test_warm_start.cpp)
cfmpc_add_test(test_solver_box_fddp
  test_box_fddp_lqr.cpp
  test_box_fddp_pendulum.cpp
  test_box_fddp_weakness.cpp)

# Real-time discipline, proven two ways: every malloc (operator new ends there) counted between markers, and
# Eigen's own check (EIGEN_RUNTIME_NO_MALLOC with assertions forced on, see the source).
# The counting one interposes malloc, which no sanitizer runtime tolerates.
if(CFMPC_CAN_COUNT_ALLOCATIONS)
  cfmpc_add_test(test_solver_box_fddp_allocation test_box_fddp_allocation.cpp ${PROJECT_SOURCE_DIR}/tests/support/count_allocations.cpp
    LABELS allocation)
endif()
cfmpc_add_test(test_solver_box_fddp_eigen_no_malloc test_box_fddp_eigen_no_malloc.cpp)
target_compile_definitions(test_solver_box_fddp_eigen_no_malloc PRIVATE EIGEN_RUNTIME_NO_MALLOC)

# Box-FDDP on the robot: the benchmark OCP (docs/benchmark-ocp.md, built by
# tests/support/benchmark_ocp.hpp) with 0, 1 and 2 contacts, cold and warm.
cfmpc_add_test(test_solver_box_fddp_lwr test_box_fddp_lwr.cpp)

# The backward pass's Euler-structured products (solver/detail/backward_pass_kernels.hpp), which
# replace dense ones for speed, against those dense products, and the solver with and without them on
# the benchmark OCP.
cfmpc_add_test(test_solver_box_fddp_euler_structure test_box_fddp_euler_structure.cpp)
# The hand-written fixed-size products of those kernels, the box-QP's Cholesky factor and the matrix-vector
# products of the box-QP, the value update and the rollout, bit for bit against
# Eigen's, so that they move no figure.
cfmpc_add_test(test_solver_lazy_product test_lazy_product.cpp)
cfmpc_add_test(test_solver_llt_in_place test_llt_in_place.cpp)
cfmpc_add_test(test_solver_matrix_vector_product test_matrix_vector_product.cpp)
