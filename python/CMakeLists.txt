# The Python bindings: a package `cfmpc` (python/cfmpc) around a compiled `_cfmpc` extension, built
# when pybind11 and Python 3's development files are found. The build tree holds the package in
# ${CMAKE_CURRENT_BINARY_DIR} (PYTHONPATH=build/python), the install in CFMPC_PYTHON_INSTALL_DIR.

# Debian's pybind11 and NumPy belong to Debian's interpreter, which need not be the first python3 on
# PATH (a pyenv's, say): it is the default unless Python3_EXECUTABLE names another.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python 3 interpreter the bindings are built for")
endif()
# pybind11 2.10 picks up an already found Python3 (its "new" FindPython mode), so the interpreter the
# extension is built for is the one given as Python3_EXECUTABLE.
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(NOT Python3_FOUND)
  message(STATUS "cfmpc: Python 3 development files not found (Debian: python3-dev), so no Python bindings")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "cfmpc: pybind11 not found (Debian: pybind11-dev), so no Python bindings")
  return()
endif()
message(STATUS "cfmpc: Python bindings for ${Python3_EXECUTABLE} (pybind11 ${pybind11_VERSION})")

# Where the interpreter looks under a prefix: its own platlib relative to its own prefix, which is
# lib/python3.X/site-packages for CPython, a pyenv's or a virtualenv's. Debian's python3 puts its
# default under local/ (/usr/local/lib/python3.X/dist-packages, relative to /usr) and looks in
# lib/python3.X/dist-packages under both /usr/local and /usr, so the local/ is dropped. Neither
# CMAKE_INSTALL_LIBDIR (lib/x86_64-linux-gnu for the prefix /usr) nor lib/python3/dist-packages under
# /usr/local is on Debian's sys.path.
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
    "import os, sysconfig; d = os.path.relpath(sysconfig.get_path('platlib'), sysconfig.get_config_var('platbase')); print(d[len('local/'):] if d.startswith('local/') else d)"
  OUTPUT_VARIABLE cfmpc_python_platlib OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE cfmpc_python_platlib_failed)
if(cfmpc_python_platlib_failed OR cfmpc_python_platlib STREQUAL "" OR IS_ABSOLUTE "${cfmpc_python_platlib}"
   OR cfmpc_python_platlib MATCHES "^\\.\\.")
  set(cfmpc_python_platlib "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages")
endif()
# A build directory configured before kept the old default, which no python3 finds: replace it.
if(NOT DEFINED CACHE{CFMPC_PYTHON_INSTALL_DIR} OR CFMPC_PYTHON_INSTALL_DIR STREQUAL "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages")
  set(CFMPC_PYTHON_INSTALL_DIR "${cfmpc_python_platlib}" CACHE STRING
      "Where cmake --install puts the cfmpc Python package (relative to the prefix, or absolute)" FORCE)
endif()
if(IS_ABSOLUTE "${CFMPC_PYTHON_INSTALL_DIR}")
  message(STATUS "cfmpc: the Python package installs to ${CFMPC_PYTHON_INSTALL_DIR}/cfmpc")
else()
  message(STATUS "cfmpc: the Python package installs to <prefix>/${CFMPC_PYTHON_INSTALL_DIR}/cfmpc")
endif()

pybind11_add_module(_cfmpc
  src/module.cpp
  src/arrays.cpp
  src/bind_model.cpp
  src/bind_dynamics.cpp
  src/bind_ocp.cpp
  src/bind_solver.cpp
  src/bind_controller.cpp
  src/bind_estimation.cpp
  src/bind_sim.cpp
  src/bind_scenario.cpp
)
target_link_libraries(_cfmpc PRIVATE cfmpc::cfmpc cfmpc::scenario)
# The MuJoCo plant's class only where its library is built (the top level's CFMPC_HAVE_MUJOCO).
if(TARGET cfmpc::mujoco)
  target_sources(_cfmpc PRIVATE src/bind_mujoco.cpp)
  target_link_libraries(_cfmpc PRIVATE cfmpc::mujoco)
  target_compile_definitions(_cfmpc PRIVATE CFMPC_PYTHON_MUJOCO)
endif()
target_compile_options(_cfmpc PRIVATE ${cfmpc_warnings})
# The package beside the extension in the build tree, so that it imports from there as installed.
set(cfmpc_python_package_dir ${CMAKE_CURRENT_BINARY_DIR}/cfmpc)
set_target_properties(_cfmpc PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${cfmpc_python_package_dir})
file(GLOB cfmpc_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cfmpc/*.py)
foreach(source ${cfmpc_python_sources})
  get_filename_component(name ${source} NAME)
  configure_file(${source} ${cfmpc_python_package_dir}/${name} COPYONLY)
endforeach()

# Installed: the extension finds libcfmpc*.so in the prefix's library directory.
if(IS_ABSOLUTE "${CFMPC_PYTHON_INSTALL_DIR}")
  set(cfmpc_python_install_full "${CFMPC_PYTHON_INSTALL_DIR}/cfmpc")
else()
  set(cfmpc_python_install_full "${CMAKE_INSTALL_PREFIX}/${CFMPC_PYTHON_INSTALL_DIR}/cfmpc")
endif()
file(RELATIVE_PATH cfmpc_lib_from_python ${cfmpc_python_install_full} ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(_cfmpc PROPERTIES INSTALL_RPATH "$ORIGIN/${cfmpc_lib_from_python}")
install(TARGETS _cfmpc LIBRARY DESTINATION ${CFMPC_PYTHON_INSTALL_DIR}/cfmpc)
install(FILES ${cfmpc_python_sources} DESTINATION ${CFMPC_PYTHON_INSTALL_DIR}/cfmpc)

# The C++ side of the tests' comparisons and of benchmarks/bench_update.py (not installed).
add_executable(cfmpc_python_reference tests/cpp_reference.cpp)
target_link_libraries(cfmpc_python_reference PRIVATE cfmpc::cfmpc)
if(TARGET cfmpc::mujoco)
  target_link_libraries(cfmpc_python_reference PRIVATE cfmpc::mujoco)
  target_compile_definitions(cfmpc_python_reference PRIVATE CFMPC_PYTHON_MUJOCO)
endif()
target_compile_options(cfmpc_python_reference PRIVATE ${cfmpc_warnings})

# The pytest suite, as one ctest test, where pytest is there to run it.
if(CFMPC_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy"
                  RESULT_VARIABLE cfmpc_pytest_missing OUTPUT_QUIET ERROR_QUIET)
  if(cfmpc_pytest_missing)
    message(STATUS "cfmpc: pytest or NumPy not found for ${Python3_EXECUTABLE} (Debian: python3-pytest, python3-numpy), so no Python tests")
  else()
    add_test(NAME Python.Pytest
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(Python.Pytest PROPERTIES
      LABELS python TIMEOUT 300
      ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};CFMPC_SOURCE_DIR=${PROJECT_SOURCE_DIR};CFMPC_CPP_REFERENCE=$<TARGET_FILE:cfmpc_python_reference>")
  endif()
endif()

# The installed package: `cmake --install` to a scratch prefix, then `import cfmpc` from there alone.
if(CFMPC_BUILD_TESTS)
  add_test(NAME Python.InstallImport
    COMMAND ${CMAKE_COMMAND}
      -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_import
      -DPYTHON=${Python3_EXECUTABLE}
      -DPACKAGE_DIR=${CFMPC_PYTHON_INSTALL_DIR}
      -DCONFIG=$<CONFIG>
      -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_install_import.cmake)
  set_tests_properties(Python.InstallImport PROPERTIES LABELS "python;install" TIMEOUT 300)
endif()
