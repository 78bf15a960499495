# cfmpc_mujoco_render: offscreen images and videos of MuJoCo simulations (include/cfmpc/mujoco/), a
# static library built when MuJoCo and EGL are found. Sets CFMPC_HAVE_MUJOCO_RENDER ON or OFF in the
# scope that includes this file, and says why when OFF.
#
# Only EGL is linked, no OpenGL library: MuJoCo's renderer loads its OpenGL functions itself, through
# the GetProcAddress of the GL platform library already in the process (libEGL here). The headless
# context also needs a driver at run time: Mesa's EGL vendor library and, without a GPU, its
# software rasteriser (Debian: libegl-mesa0, libgl1-mesa-dri).
get_filename_component(_cfmpc_render_root "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)

set(CFMPC_HAVE_MUJOCO_RENDER OFF)
if(NOT DEFINED CFMPC_WITH_MUJOCO OR CFMPC_WITH_MUJOCO)
  # MuJoCo's package config requires OpenGL's headers and library (find_dependency(OpenGL)).
  find_package(mujoco QUIET)
  find_path(CFMPC_EGL_INCLUDE_DIR EGL/egl.h)
  find_library(CFMPC_EGL_LIBRARY NAMES EGL)
endif()

if(DEFINED CFMPC_WITH_MUJOCO AND NOT CFMPC_WITH_MUJOCO)
  message(STATUS "cfmpc: CFMPC_WITH_MUJOCO is OFF, so cfmpc_mujoco_render is not built")
elseif(NOT mujoco_FOUND)
  message(STATUS "cfmpc: MuJoCo not found (libmujoco-dev, and the OpenGL headers its CMake package requires: libgl-dev), so cfmpc_mujoco_render is not built")
elseif(NOT CFMPC_EGL_INCLUDE_DIR OR NOT CFMPC_EGL_LIBRARY)
  message(STATUS "cfmpc: EGL not found (EGL/egl.h and libEGL, Debian: libegl-dev), so cfmpc_mujoco_render is not built")
else()
  add_library(cfmpc_mujoco_render STATIC
    ${_cfmpc_render_root}/src/mujoco/frame_recorder.cpp
    ${_cfmpc_render_root}/src/mujoco/mujoco_renderer.cpp
    ${_cfmpc_render_root}/src/mujoco/png_image.cpp)
  target_include_directories(cfmpc_mujoco_render
    PUBLIC ${_cfmpc_render_root}/include
    PRIVATE ${CFMPC_EGL_INCLUDE_DIR})
  target_link_libraries(cfmpc_mujoco_render PUBLIC mujoco::mujoco PRIVATE ${CFMPC_EGL_LIBRARY})
  target_compile_features(cfmpc_mujoco_render PUBLIC cxx_std_17)
  target_compile_options(cfmpc_mujoco_render PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
  set(CFMPC_HAVE_MUJOCO_RENDER ON)
  message(STATUS "cfmpc: MuJoCo ${mujoco_VERSION} and EGL found, cfmpc_mujoco_render is built")
endif()
unset(_cfmpc_render_root)
