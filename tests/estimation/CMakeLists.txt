# The momentum observer of external joint torques, and the Cᵀ v it needs (dynamics/coriolis_transpose.hpp).
cfmpc_add_test(test_estimation_momentum_observer test_momentum_observer.cpp)

# The contact localizer: its least-squares fits, the link surfaces its particles live on, and the
# filter itself against exact and noisy external torques.
cfmpc_add_test(test_estimation_nonnegative_least_squares test_nonnegative_least_squares.cpp)
cfmpc_add_test(test_estimation_link_surface test_link_surface.cpp)
cfmpc_add_test(test_estimation_contact_particle_filter test_contact_particle_filter.cpp)

# The observer's and the filter's update() allocate nothing, counted through
# tests/support/count_allocations.cpp (malloc interposed); where that cannot work (sanitizers, see
# tests/CMakeLists.txt) the count is compiled out.
cfmpc_add_counting_test(test_estimation_allocation test_estimation_allocation.cpp)

# The offset-free MPC's estimates: the arm's gravity parameters, and the disturbance it hands on.
cfmpc_add_test(test_estimation_gravity_parameter_estimator test_gravity_parameter_estimator.cpp)
cfmpc_add_test(test_estimation_disturbance_estimator test_disturbance_estimator.cpp)
cfmpc_add_test(test_estimation_joint_torque_feedback test_joint_torque_feedback.cpp)
cfmpc_add_test(test_estimation_joint_velocity_filter test_joint_velocity_filter.cpp)

# The base sensor's observer of the external wrench, and the estimator a robot runs on its sensors.
cfmpc_add_test(test_estimation_base_wrench_observer test_base_wrench_observer.cpp)
cfmpc_add_test(test_estimation_proprioceptive_contact_estimator test_proprioceptive_contact_estimator.cpp)
