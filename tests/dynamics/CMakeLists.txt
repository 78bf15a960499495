cfmpc_add_test(test_dynamics_derivatives test_derivatives.cpp)
cfmpc_add_test(test_dynamics_identities test_identities.cpp)
cfmpc_add_test(test_dynamics_argument_size test_argument_size.cpp)
cfmpc_add_test(test_dynamics_coriolis_transpose test_coriolis_transpose.cpp)
# The Cholesky kernels bit for bit against the plain loops they replaced.
cfmpc_add_test(test_dynamics_cholesky test_cholesky.cpp)
# The backward sweep's B_k entry by entry against its Eigen form, bit for bit.
cfmpc_add_test(test_dynamics_coriolis_matrix test_coriolis_matrix.cpp)

# Against Orocos KDL (reference chain built from the URDF by tests/reference/kdl_chain.cpp).
find_package(orocos_kdl REQUIRED)
cfmpc_add_test(test_dynamics_against_kdl test_against_kdl.cpp ${PROJECT_SOURCE_DIR}/tests/reference/kdl_chain.cpp
  LIBS ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model)
target_include_directories(test_dynamics_against_kdl PRIVATE ${orocos_kdl_INCLUDE_DIRS})

# Against MuJoCo, if installed (it reads the URDF with its own parser).
find_package(mujoco QUIET)
if(mujoco_FOUND)
  cfmpc_add_test(test_dynamics_against_mujoco test_against_mujoco.cpp LIBS mujoco::mujoco)
endif()
cfmpc_add_test(test_dynamics_gravity_regressor test_gravity_regressor.cpp)
