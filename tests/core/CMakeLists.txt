# The robot-free OCP (paper §III): the shooting problem and the linear-quadratic node it is tested
# with (the LQ problems of tests/support/lqr_problems.hpp).
cfmpc_add_test(test_core_shooting_problem test_shooting_problem.cpp)
