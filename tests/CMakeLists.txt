find_package(GTest REQUIRED)
include(GoogleTest)

# cfmpc_add_test(NAME source... [LIBS lib...] [LABELS label...]): one GoogleTest binary, each TEST
# a ctest test (carrying LABELS, if given).
function(cfmpc_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE cfmpc::cfmpc GTest::gtest GTest::gtest_main ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    CFMPC_MODEL_DIR="${PROJECT_SOURCE_DIR}/models"
    CFMPC_TEST_MODEL_DIR="${PROJECT_SOURCE_DIR}/tests/models")
  if(ARG_LABELS)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# The allocation-counting tests (label "allocation") replace malloc and friends, or operator new,
# in the test binary and forward to glibc's __libc_malloc. A sanitizer runtime intercepts the same
# functions: memory from the replacements then reaches the sanitizer's free() ("attempting free on
# address which was not malloc()-ed"), and the sanitizer's own allocations would be counted. So with
# any sanitizer these tests are not built: they cannot measure anything there.
set(CFMPC_CAN_COUNT_ALLOCATIONS ON)
if(NOT CMAKE_SYSTEM_NAME STREQUAL "Linux")
  set(CFMPC_CAN_COUNT_ALLOCATIONS OFF)  # the replacements need glibc's __libc_malloc
elseif(CFMPC_SANITIZE OR CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(CFMPC_CAN_COUNT_ALLOCATIONS OFF)
  message(STATUS "cfmpc: sanitizers on, so the allocation-counting tests (label allocation) are not built")
endif()

# cfmpc_add_counting_test(NAME source...): a test binary some of whose tests count allocations
# through tests/support/count_allocations.cpp; where that cannot work they are compiled out
# (CFMPC_TEST_NO_ALLOCATION_COUNTING) and the rest still runs.
function(cfmpc_add_counting_test name)
  if(CFMPC_CAN_COUNT_ALLOCATIONS)
    cfmpc_add_test(${name} ${ARGN} ${PROJECT_SOURCE_DIR}/tests/support/count_allocations.cpp)
  else()
    cfmpc_add_test(${name} ${ARGN})
    target_compile_definitions(${name} PRIVATE CFMPC_TEST_NO_ALLOCATION_COUNTING)
  endif()
endfunction()

# The layers of docs/ARCHITECTURE.md: no include from a lower layer into a higher one, none between
# sim/ and mpc/, none into another layer's detail/; and the check catches each planted form of
# violation.
add_test(NAME IncludeLayers.FollowTheArchitecture
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-include-layers.sh ${PROJECT_SOURCE_DIR})
add_test(NAME IncludeLayers.CatchPlantedViolations
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-include-layers.sh --self-test)
set_tests_properties(IncludeLayers.FollowTheArchitecture IncludeLayers.CatchPlantedViolations PROPERTIES LABELS layers)

# One folder per layer of include/cfmpc/ that has logic to test (docs/ARCHITECTURE.md, "Tests"), in
# the order of the layers; each binary is test_<layer>_<name>.
add_subdirectory(spatial)
add_subdirectory(model)
add_subdirectory(dynamics)
add_subdirectory(core)
add_subdirectory(solver)
add_subdirectory(ocp)
add_subdirectory(mpc)
add_subdirectory(estimation)
add_subdirectory(sim)
add_subdirectory(scenario)
add_subdirectory(install)
# The MuJoCo plant (cfmpc::mujoco), where MuJoCo is found; without it these tests are not built, and
# the configure step says so.
if(CFMPC_HAVE_MUJOCO)
  include(mujoco/plant_tests.cmake)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/CMakeLists.txt)
    add_subdirectory(mujoco)
  endif()
else()
  message(STATUS "cfmpc: no MuJoCo plant (CFMPC_WITH_MUJOCO is OFF, or MuJoCo was not found), so its tests (label mujoco) are not built")
endif()

# scripts/test-sanitized.sh names the test binaries it runs under ASan+UBSan in
# CFMPC_SANITIZED_TARGETS; one target depending on all of them lets make build them in parallel
# (CMake's top-level Makefile builds several --target goals one after the other).
set(CFMPC_SANITIZED_TARGETS "" CACHE STRING "Targets that cfmpc_sanitized_targets builds (scripts/test-sanitized.sh)")
if(CFMPC_SANITIZED_TARGETS)
  add_custom_target(cfmpc_sanitized_targets)
  add_dependencies(cfmpc_sanitized_targets ${CFMPC_SANITIZED_TARGETS})
endif()
