# The MuJoCo renderer's tests. The source is named from this file's folder, so this block works both
# included from tests/CMakeLists.txt and as a subdirectory.
if(TARGET cfmpc_mujoco_render)
  cfmpc_add_test(test_mujoco_renderer ${CMAKE_CURRENT_LIST_DIR}/test_mujoco_renderer.cpp LIBS cfmpc_mujoco_render)
endif()
