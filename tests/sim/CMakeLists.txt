cfmpc_add_test(test_sim_penetration test_penetration.cpp)
cfmpc_add_test(test_sim_joint_encoder test_joint_encoder.cpp)
cfmpc_add_test(test_sim_rigid_body_plant test_rigid_body_plant.cpp)
cfmpc_add_test(test_sim_contact_feedback_channel test_contact_feedback_channel.cpp)
cfmpc_add_test(test_sim_simulator test_simulator.cpp)
cfmpc_add_test(test_sim_proprioceptive_feedback test_proprioceptive_feedback.cpp)

# The base wrench against Orocos KDL (reference chain built from the URDF by tests/reference/kdl_chain.cpp).
find_package(orocos_kdl REQUIRED)
cfmpc_add_test(test_sim_plant_base_wrench test_plant_base_wrench.cpp ${PROJECT_SOURCE_DIR}/tests/reference/kdl_chain.cpp
  LIBS ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model)
target_include_directories(test_sim_plant_base_wrench PRIVATE ${orocos_kdl_INCLUDE_DIRS})

# Counts heap allocations by interposing malloc, which needs glibc and no sanitizer runtime.
if(CFMPC_CAN_COUNT_ALLOCATIONS)
  cfmpc_add_test(test_sim_simulator_allocation test_simulator_allocation.cpp ${PROJECT_SOURCE_DIR}/tests/support/count_allocations.cpp
    LABELS allocation)
endif()
