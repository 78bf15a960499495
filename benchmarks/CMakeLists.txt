find_package(benchmark REQUIRED)

# The installed binary finds the installed model, and a shared libcfmpc, relative to itself.
file(RELATIVE_PATH CFMPC_MODEL_DIR_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/cfmpc/models)
file(RELATIVE_PATH CFMPC_LIB_DIR_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})

# cfmpc_add_benchmark(NAME SOURCE): build/benchmarks/NAME, installed to bin/.
function(cfmpc_add_benchmark name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE cfmpc::cfmpc benchmark::benchmark)
  # The benchmark OCP and its MPC protocol (docs/benchmark-ocp.md), which the tests pin down too:
  # tests/support/benchmark_ocp.hpp and mpc_protocol.hpp, included as "support/...".
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    CFMPC_SOURCE_MODEL_DIR="${CFMPC_SOURCE_MODEL_DIR}"
    CFMPC_INSTALLED_MODEL_DIR_FROM_BIN="${CFMPC_MODEL_DIR_FROM_BIN}")
  target_compile_options(${name} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
  set_target_properties(${name} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/benchmarks
    INSTALL_RPATH "$ORIGIN/${CFMPC_LIB_DIR_FROM_BIN}")
endfunction()

cfmpc_add_benchmark(cfmpc_bench_dynamics bench_dynamics.cpp)
cfmpc_add_benchmark(cfmpc_bench_solver bench_solver.cpp)
cfmpc_add_benchmark(cfmpc_bench_mpc bench_mpc.cpp)
cfmpc_add_benchmark(cfmpc_bench_estimation bench_estimation.cpp)
target_link_libraries(cfmpc_bench_mpc PRIVATE cfmpc::scenario)  # the scenario files it times
# The scenarios are not installed; the installed binary is pointed at them with --scenario-dir.
target_compile_definitions(cfmpc_bench_mpc PRIVATE CFMPC_SOURCE_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/examples/scenarios")

# The driver of scripts/count-instructions.sh: a build-tree tool, not installed.
cfmpc_add_benchmark(cfmpc_count_update count_update.cpp)

install(TARGETS cfmpc_bench_dynamics cfmpc_bench_solver cfmpc_bench_mpc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Smoke test: builds and runs each matched benchmark briefly, twice so that the statistics run too.
# It checks only that the benchmarks run; it asserts nothing about their timings.
if(CFMPC_BUILD_TESTS)
  add_test(NAME BenchDynamicsSmoke
    COMMAND cfmpc_bench_dynamics --benchmark_min_time=0.01 --benchmark_repetitions=2
            "--benchmark_filter=BM_(ForwardKinematics|FrameJacobian|ForwardDynamics.*|RneaDerivatives)$")
  set_tests_properties(BenchDynamicsSmoke PROPERTIES
    LABELS benchmark
    TIMEOUT 120
    FAIL_REGULAR_EXPRESSION "ERROR OCCURRED")
  add_test(NAME BenchSolverSmoke
    COMMAND cfmpc_bench_solver --benchmark_min_time=0.01 --benchmark_repetitions=1
            "--benchmark_filter=BM_(NodeCalcDiff|SolverIteration|SolverConvergedWarm)/contacts:[02]")
  set_tests_properties(BenchSolverSmoke PROPERTIES LABELS benchmark TIMEOUT 300 FAIL_REGULAR_EXPRESSION "ERROR OCCURRED")
  # The first 6 s of each scenario (obstacle's first contact is at 5.1 s, hybrid's at ~3 s): recording
  # the whole of both would take about half a minute.
  add_test(NAME BenchMpcSmoke
    COMMAND cfmpc_bench_mpc --benchmark_min_time=0.01 --benchmark_repetitions=1 --scenario-seconds=6)
  set_tests_properties(BenchMpcSmoke PROPERTIES LABELS benchmark TIMEOUT 300 FAIL_REGULAR_EXPRESSION "ERROR OCCURRED")
endif()
