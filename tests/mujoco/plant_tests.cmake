# The MuJoCo plant's tests (included from tests/CMakeLists.txt when cfmpc::mujoco is built).
cfmpc_add_test(test_mujoco_plant mujoco/test_mujoco_plant.cpp LIBS cfmpc::mujoco mujoco::mujoco LABELS mujoco)
if(CFMPC_CAN_COUNT_ALLOCATIONS)
  cfmpc_add_test(test_mujoco_plant_allocation mujoco/test_mujoco_plant_allocation.cpp
    ${PROJECT_SOURCE_DIR}/tests/support/count_allocations.cpp LIBS cfmpc::mujoco LABELS "allocation;mujoco")
endif()
cfmpc_add_test(test_plant_friction mujoco/test_plant_friction.cpp LIBS cfmpc::mujoco LABELS mujoco)
cfmpc_add_test(test_mujoco_joint_torque mujoco/test_mujoco_joint_torque.cpp LIBS cfmpc::mujoco mujoco::mujoco LABELS mujoco)
cfmpc_add_test(test_mujoco_base_wrench mujoco/test_mujoco_base_wrench.cpp LIBS cfmpc::mujoco mujoco::mujoco LABELS mujoco)
