cmake_minimum_required(VERSION 3.16)
project(cfmpc VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Contact-feedback model predictive control for torque-controlled arms")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CFMPC_BUILD_TESTS "Build the tests" ON)
option(CFMPC_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(CFMPC_BUILD_EXAMPLES "Build the examples" ON)
option(CFMPC_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (Clang only)" OFF)
option(CFMPC_BUILD_PYTHON "Build the Python bindings (python/) when pybind11 and Python 3's development files are found" ON)
# CFMPC_SANITIZE: empty, or a -fsanitize= list such as "address,undefined" or "thread". It applies to
# everything built here (library, tests, examples, benchmarks); timings of such a build mean nothing.
# Debug information is the build type's choice (-g doubles an instrumented compile here).
set(CFMPC_SANITIZE "" CACHE STRING "Sanitizers to build with (-fsanitize=<list>), e.g. address,undefined or thread")
if(CFMPC_SANITIZE)
  add_compile_options(-fsanitize=${CFMPC_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${CFMPC_SANITIZE})
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)
find_package(Threads REQUIRED)  # RealTimeRunner's MPC thread

set(cfmpc_warnings $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)

# cfmpc::cfmpc — everything a controller needs, and the built-in simulator: model, dynamics, the
# robot-free OCP core, the solver, the contact OCP, the MPC, contact estimation, sim. Eigen and urdfdom only.
add_library(cfmpc
  src/model/collision_shape.cpp
  src/model/data.cpp
  src/model/model.cpp
  src/model/urdf.cpp
  src/dynamics/argument_size.cpp
  src/dynamics/base_wrench.cpp
  src/dynamics/cholesky.cpp
  src/dynamics/coriolis_transpose.cpp
  src/dynamics/crba.cpp
  src/dynamics/forward_dynamics.cpp
  src/dynamics/forward_dynamics_derivatives.cpp
  src/dynamics/gravity_regressor.cpp
  src/dynamics/kinematics.cpp
  src/dynamics/rnea.cpp
  src/dynamics/rnea_derivatives.cpp
  src/core/action_model.cpp
  src/core/lqr_action.cpp
  src/core/numdiff_action.cpp
  src/core/shooting_problem.cpp
  src/solver/box_fddp.cpp
  src/solver/solver_status.cpp
  src/solver/warm_start.cpp
  src/spatial/inertia.cpp
  src/ocp/contact_dynamics_action.cpp
  src/ocp/contact_feedback_check.cpp
  src/ocp/contact_ocp.cpp
  src/ocp/known_joint_torque.cpp
  src/ocp/contact_set.cpp
  src/ocp/cost.cpp
  src/ocp/costs/contact_force_barrier_cost.cpp
  src/ocp/costs/contact_force_regulation_cost.cpp
  src/ocp/costs/control_cost.cpp
  src/ocp/costs/cost_checks.cpp
  src/ocp/costs/frame_orientation_cost.cpp
  src/ocp/costs/frame_position_cost.cpp
  src/ocp/costs/joint_posture_cost.cpp
  src/ocp/costs/joint_velocity_cost.cpp
  src/ocp/costs/link_set.cpp
  src/ocp/costs/state_limit_cost.cpp
  src/ocp/node_state.cpp
  src/ocp/numdiff_cost.cpp
  src/ocp/spring_contact.cpp
  src/mpc/contact_stiffness_estimator.cpp
  src/mpc/controller.cpp
  src/mpc/real_time_runner.cpp
  src/mpc/reference_trajectory.cpp
  src/estimation/base_wrench_observer.cpp
  src/estimation/contact_particle_filter.cpp
  src/estimation/disturbance_estimator.cpp
  src/estimation/gravity_parameter_estimator.cpp
  src/estimation/joint_torque_feedback.cpp
  src/estimation/joint_velocity_filter.cpp
  src/estimation/link_surface.cpp
  src/estimation/momentum_observer.cpp
  src/estimation/nonnegative_least_squares.cpp
  src/estimation/proprioceptive_contact_estimator.cpp
  src/sim/contact_feedback_channel.cpp
  src/sim/contact_material.cpp
  src/sim/convex_penetration.cpp
  src/sim/human_hand.cpp
  src/sim/joint_encoder.cpp
  src/sim/model_errors.cpp
  src/sim/obstacle.cpp
  src/sim/penetration.cpp
  src/sim/plant_settings.cpp
  src/sim/rigid_body_plant.cpp
  src/sim/simulator.cpp
  src/sim/step_stability.cpp
  src/sim/true_contacts.cpp
)
add_library(cfmpc::cfmpc ALIAS cfmpc)
target_include_directories(cfmpc PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(cfmpc PUBLIC cxx_std_17)
target_link_libraries(cfmpc PUBLIC Eigen3::Eigen Threads::Threads PRIVATE urdfdom::urdfdom_model ${console_bridge_LIBRARIES})
target_compile_options(cfmpc PRIVATE ${cfmpc_warnings})
set_target_properties(cfmpc PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

# cfmpc::mujoco — a second plant on MuJoCo's physics (sim/plant.hpp's interface), when MuJoCo is
# found. Its headers do not include MuJoCo's; cfmpc::cfmpc does not need it.
option(CFMPC_WITH_MUJOCO "Build cfmpc::mujoco (the MuJoCo plant) when find_package(mujoco) finds MuJoCo" ON)
set(CFMPC_HAVE_MUJOCO OFF)
if(CFMPC_WITH_MUJOCO)
  find_package(mujoco QUIET)
  if(mujoco_FOUND)
    set(CFMPC_HAVE_MUJOCO ON)
  else()
    message(STATUS "cfmpc: MuJoCo not found (Debian: libmujoco-dev), so no cfmpc::mujoco and no MuJoCo plant")
  endif()
endif()
if(CFMPC_HAVE_MUJOCO)
  add_library(cfmpc_mujoco src/mujoco/mujoco_plant.cpp)
  add_library(cfmpc::mujoco ALIAS cfmpc_mujoco)
  set_target_properties(cfmpc_mujoco PROPERTIES EXPORT_NAME mujoco VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  target_link_libraries(cfmpc_mujoco PUBLIC cfmpc::cfmpc PRIVATE mujoco::mujoco)
  target_compile_options(cfmpc_mujoco PRIVATE ${cfmpc_warnings})
  # Offscreen images of a MuJoCo run (cfmpc_scenario --render), where EGL is found; not installed.
  include(cmake/CfmpcMujocoRender.cmake)
endif()

# cfmpc::scenario — the experiment (paper §IV): scenario files (yaml-cpp), the closed-loop runner
# over a sim::Plant, its log, metrics, summary and gnuplot plots. Above both sim/ and mpc/.
find_package(yaml-cpp REQUIRED)
add_library(cfmpc_scenario_library
  src/scenario/gravity_calibration.cpp
  src/scenario/scenario.cpp
  src/scenario/scenario_log.cpp
  src/scenario/scenario_metrics.cpp
  src/scenario/scenario_plant.cpp
  src/scenario/scenario_plots.cpp
  src/scenario/scenario_runner.cpp
  src/scenario/scenario_summary.cpp
)
add_library(cfmpc::scenario ALIAS cfmpc_scenario_library)
set_target_properties(cfmpc_scenario_library PROPERTIES
  OUTPUT_NAME cfmpc_scenario EXPORT_NAME scenario VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_link_libraries(cfmpc_scenario_library PUBLIC cfmpc::cfmpc PRIVATE yaml-cpp urdfdom::urdfdom_model)
if(CFMPC_HAVE_MUJOCO)
  target_link_libraries(cfmpc_scenario_library PRIVATE cfmpc::mujoco)
  target_compile_definitions(cfmpc_scenario_library PRIVATE CFMPC_HAVE_MUJOCO)
endif()
target_compile_options(cfmpc_scenario_library PRIVATE ${cfmpc_warnings})

# The robot models and the scenario files ship with the package, in the source tree's relative
# layout (share/cfmpc/models, share/cfmpc/examples/scenarios), so that a scenario file's relative
# `model` path holds in both places; nothing of the source tree is compiled in.
set(CFMPC_SOURCE_MODEL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/models)

# The scenario runner (paper §IV): cfmpc_scenario FILE [--no-contact-feedback] [--out DIR] [--set KEY=VALUE]...
add_executable(cfmpc_scenario src/tools/cfmpc_scenario.cpp)
target_link_libraries(cfmpc_scenario PRIVATE cfmpc::scenario)
if(CFMPC_HAVE_MUJOCO_RENDER)
  target_link_libraries(cfmpc_scenario PRIVATE cfmpc::mujoco cfmpc_mujoco_render)
  target_compile_definitions(cfmpc_scenario PRIVATE CFMPC_HAVE_MUJOCO_RENDER)
endif()
target_compile_options(cfmpc_scenario PRIVATE ${cfmpc_warnings})
file(RELATIVE_PATH CFMPC_LIB_DIR_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(cfmpc_scenario PROPERTIES INSTALL_RPATH "$ORIGIN/${CFMPC_LIB_DIR_FROM_BIN}")

install(TARGETS cfmpc_scenario RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(cfmpc_export_sets cfmpc:cfmpcTargets cfmpc_scenario_library:cfmpcScenarioTargets)
if(CFMPC_HAVE_MUJOCO)
  list(INSERT cfmpc_export_sets 1 cfmpc_mujoco:cfmpcMujocoTargets)
endif()
foreach(target_and_set ${cfmpc_export_sets})
  string(REPLACE ":" ";" target_and_set ${target_and_set})
  list(GET target_and_set 0 target)
  list(GET target_and_set 1 export_set)
  install(TARGETS ${target} EXPORT ${export_set}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT ${export_set} NAMESPACE cfmpc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cfmpc)
endforeach()
# The headers of what is installed: the renderer (cfmpc_mujoco_render) is not, and the MuJoCo plant's
# own header only where cfmpc::mujoco is built (its settings are the scenario layer's too, and need
# no MuJoCo).
set(cfmpc_uninstalled_headers frame_recorder.hpp mujoco_renderer.hpp png_image.hpp)
if(NOT CFMPC_HAVE_MUJOCO)
  list(APPEND cfmpc_uninstalled_headers mujoco_plant.hpp)
endif()
set(cfmpc_header_excludes)
foreach(header ${cfmpc_uninstalled_headers})
  list(APPEND cfmpc_header_excludes PATTERN "mujoco/${header}" EXCLUDE)
endforeach()
install(DIRECTORY include/cfmpc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} ${cfmpc_header_excludes})
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cfmpc/models)
install(DIRECTORY examples/scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cfmpc/examples/scenarios)
configure_package_config_file(cmake/cfmpcConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/cfmpcConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cfmpc
  PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cfmpcConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cfmpcConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/cfmpcConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cfmpc)

if(CFMPC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CFMPC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(CFMPC_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(CFMPC_BUILD_PYTHON)
  add_subdirectory(python)
endif()
# Always: it builds the libFuzzer binaries with CFMPC_BUILD_FUZZERS and the replay tests with CFMPC_BUILD_TESTS.
add_subdirectory(fuzz)
