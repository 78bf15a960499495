# Installs the cfmpc build tree to a fresh prefix and imports the installed Python package from there
# with the interpreter it was built for (not the build tree's: the working directory is the scratch
# directory, and PYTHONPATH names the prefix's package directory alone). It loads the installed model
# and runs the installed obstacle scenario for a few periods, so that the extension's RPATH to the
# prefix's libraries and the installed data are checked too. Any failed step fails the test.
#
# cmake -DBUILD_DIR=<cfmpc build> -DWORK_DIR=<scratch> -DPYTHON=<interpreter>
#       -DPACKAGE_DIR=<CFMPC_PYTHON_INSTALL_DIR> [-DCONFIG=<Release|...>] -P run_install_import.cmake

foreach(var BUILD_DIR WORK_DIR PYTHON PACKAGE_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_install_import.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT CONFIG)
  set(CONFIG Release)
endif()

set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
if(IS_ABSOLUTE "${PACKAGE_DIR}")
  message(FATAL_ERROR "install import test: CFMPC_PYTHON_INSTALL_DIR is absolute (${PACKAGE_DIR}), not under a prefix")
endif()
set(site ${prefix}/${PACKAGE_DIR})

execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} --config ${CONFIG}
                RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "install import test: cmake --install failed (${result}):\n${out}${err}")
endif()
if(NOT EXISTS ${site}/cfmpc/__init__.py)
  message(FATAL_ERROR "install import test: no ${site}/cfmpc/__init__.py after the install:\n${out}")
endif()

set(script [=[
import os, sys
import cfmpc
site, prefix = sys.argv[1], sys.argv[2]
where = os.path.realpath(cfmpc._cfmpc.__file__)
assert where.startswith(os.path.realpath(site) + os.sep), f"cfmpc imported from {where}, not from {site}"
model = cfmpc.load_urdf(os.path.join(prefix, "share", "cfmpc", "models", "lwr4plus.urdf"))
scenario = cfmpc.load_scenario(os.path.join(prefix, "share", "cfmpc", "examples", "scenarios", "obstacle.yaml"),
                               ["duration=0.01"])
run = cfmpc.run_scenario(scenario)
assert run.summary.updates > 0, run.summary.to_text()
print("cfmpc installed at", where, "with", model, "and", len(run.record["time"]), "periods run")
# Without PYTHONPATH, the interpreter finds the package where the usual prefixes put it: on Debian's
# python3 (dist-packages), under both /usr/local (the default) and /usr.
package_dir = os.path.relpath(site, prefix)
paths = [p for p in sys.path if p != site]
if any(p.endswith("dist-packages") for p in paths):
    for system_prefix in ("/usr/local", "/usr"):
        assert os.path.join(system_prefix, package_dir) in paths, f"{system_prefix}/{package_dir} is not on {paths}"
    print("on sys.path without PYTHONPATH: /usr/local/" + package_dir, "and /usr/" + package_dir)
]=])
file(WRITE ${WORK_DIR}/import_installed.py "${script}")
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=PYTHONHOME PYTHONPATH=${site} PYTHONDONTWRITEBYTECODE=1
                        ${PYTHON} -s ${WORK_DIR}/import_installed.py ${site} ${prefix}
                WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}${err}")
if(NOT result EQUAL 0)
  message(FATAL_ERROR "install import test: importing the installed package failed (${result})")
endif()
