# Installs the cfmpc build tree to a fresh prefix, then configures, builds and runs a consumer
# project that finds cfmpc through that prefix alone. Any failed step fails the test.
#
# cmake -DBUILD_DIR=<cfmpc build> -DCONSUMER_DIR=<consumer sources> -DWORK_DIR=<scratch>
#       [-DCONFIG=<Release|...>] [-DGENERATOR=<generator>] -P run_install_test.cmake

foreach(var BUILD_DIR CONSUMER_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_install_test.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT CONFIG)
  set(CONFIG Release)
endif()

set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/consumer-build)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${what}:\n${out}${err}")
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "install test: ${what} failed (${result})")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

run_step("install to ${prefix}" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} --config ${CONFIG})

# No installed header needs MuJoCo's: the renderer's headers, which do, belong to a library that is
# not installed.
file(GLOB_RECURSE installed_headers ${prefix}/include/cfmpc/*.hpp)
foreach(header ${installed_headers})
  file(STRINGS ${header} mujoco_includes REGEX "#[ \t]*include[ \t]*[<\"]mujoco/")
  if(mujoco_includes)
    message(FATAL_ERROR "install test: the installed ${header} includes MuJoCo's headers: ${mujoco_includes}")
  endif()
endforeach()

set(generator_args)
if(GENERATOR)
  set(generator_args -G ${GENERATOR})
endif()
# No package registry and no system cfmpc: the package must come from the prefix.
run_step("configure the consumer" ${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${consumer_build} ${generator_args}
  -DCMAKE_BUILD_TYPE=${CONFIG} -DCMAKE_PREFIX_PATH=${prefix}
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)

file(STRINGS ${consumer_build}/CMakeCache.txt cfmpc_dir_line REGEX "^cfmpc_DIR:")
string(REGEX REPLACE "^cfmpc_DIR:[A-Z]+=" "" cfmpc_dir "${cfmpc_dir_line}")
get_filename_component(cfmpc_dir "${cfmpc_dir}" REALPATH)
get_filename_component(real_prefix "${prefix}" REALPATH)
string(FIND "${cfmpc_dir}/" "${real_prefix}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "install test: the consumer found cfmpc at '${cfmpc_dir}', not under '${real_prefix}'")
endif()

run_step("build the consumer" ${CMAKE_COMMAND} --build ${consumer_build} --config ${CONFIG} --verbose)
# A controller-only consumer must not see the scenario layer's dependency: no yaml-cpp on its
# compile or link lines (the verbose build prints them).
string(TOLOWER "${step_output}" build_lines)
if(build_lines MATCHES "yaml")
  message(FATAL_ERROR "install test: yaml-cpp appears on the controller-only consumer's build lines:\n${step_output}")
endif()
if(NOT build_lines MATCHES "libcfmpc")
  message(FATAL_ERROR "install test: the verbose build printed no link line naming libcfmpc:\n${step_output}")
endif()

find_program(app NAMES app PATHS ${consumer_build} ${consumer_build}/${CONFIG} NO_DEFAULT_PATH)
if(NOT app)
  message(FATAL_ERROR "install test: the consumer's executable is not in ${consumer_build}")
endif()
run_step("run the consumer" ${app})
if(NOT step_output MATCHES "cfmpc consumer: g\\(q0\\) = .*cfmpc consumer: u0 = ")
  message(FATAL_ERROR "install test: the consumer printed no gravity torques and MPC command")
endif()

# The installed runner on the installed scenario file: its relative `model` path must hold in the
# installed layout (share/cfmpc/examples/scenarios -> share/cfmpc/models), no source path needed.
find_program(runner NAMES cfmpc_scenario PATHS ${prefix}/bin NO_DEFAULT_PATH)
file(GLOB_RECURSE installed_scenario ${prefix}/share/cfmpc/examples/scenarios/obstacle.yaml)
if(NOT runner OR NOT installed_scenario)
  message(FATAL_ERROR "install test: bin/cfmpc_scenario or share/cfmpc/examples/scenarios/obstacle.yaml is not installed")
endif()
run_step("run the installed scenario" ${runner} ${installed_scenario} --no-plots --set duration=0.2 --out ${WORK_DIR}/obstacle)
if(NOT EXISTS ${WORK_DIR}/obstacle/summary.json)
  message(FATAL_ERROR "install test: the installed runner wrote no summary.json")
endif()
