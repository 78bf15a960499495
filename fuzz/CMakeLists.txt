# Fuzz targets for the inputs cfmpc takes from outside: URDF text, scenario YAML (with --set
# overrides), and contact feedback with the measured state into Controller::update. Each target is
# one LLVMFuzzerTestOneInput; the same sources build
#  - with CFMPC_BUILD_FUZZERS (Clang only): libFuzzer binaries fuzz_<name> (scripts/run-fuzzers.sh);
#  - with CFMPC_BUILD_TESTS (any compiler): replay binaries that run the seed corpus, the
#    regressions (inputs that once crashed or broke an invariant) as the ctest tests FuzzReplay.<name>.
set(cfmpc_fuzz_targets urdf scenario contact_feedback)
set(cfmpc_fuzz_corpus_urdf urdf)
set(cfmpc_fuzz_corpus_scenario scenario)
set(cfmpc_fuzz_corpus_contact_feedback feedback)

function(cfmpc_fuzz_target_setup target)
  # urdfdom directly too: fuzz_urdf.cpp asks it whether it accepts a file (see there).
  target_link_libraries(${target} PRIVATE cfmpc::scenario cfmpc::cfmpc urdfdom::urdfdom_model ${console_bridge_LIBRARIES})
  target_compile_definitions(${target} PRIVATE CFMPC_FUZZ_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/examples/scenarios")
  target_compile_options(${target} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
endfunction()

if(CFMPC_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CFMPC_BUILD_FUZZERS needs Clang (libFuzzer), but the C++ compiler is "
                        "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER}. Configure with CXX=clang++ "
                        "(see scripts/run-fuzzers.sh).")
  endif()
  # Coverage instrumentation in the library too: the loaders' branches are what the fuzzer explores.
  target_compile_options(cfmpc PRIVATE -fsanitize=fuzzer-no-link)
  target_compile_options(cfmpc_scenario_library PRIVATE -fsanitize=fuzzer-no-link)
  foreach(name IN LISTS cfmpc_fuzz_targets)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    cfmpc_fuzz_target_setup(fuzz_${name})
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
  # One target for all of them, so that make builds them in parallel (scripts/run-fuzzers.sh).
  add_custom_target(cfmpc_fuzzers)
  foreach(name IN LISTS cfmpc_fuzz_targets)
    add_dependencies(cfmpc_fuzzers fuzz_${name})
  endforeach()
endif()

if(CFMPC_BUILD_TESTS)
  foreach(name IN LISTS cfmpc_fuzz_targets)
    add_executable(fuzz_replay_${name} fuzz_${name}.cpp replay_main.cpp)
    cfmpc_fuzz_target_setup(fuzz_replay_${name})
    set(inputs "")
    foreach(kind corpus regressions)
      set(dir ${CMAKE_CURRENT_SOURCE_DIR}/${kind}/${cfmpc_fuzz_corpus_${name}})
      if(IS_DIRECTORY ${dir})
        list(APPEND inputs ${dir})
      endif()
    endforeach()
    add_test(NAME FuzzReplay.${cfmpc_fuzz_corpus_${name}} COMMAND fuzz_replay_${name} ${inputs})
    set_tests_properties(FuzzReplay.${cfmpc_fuzz_corpus_${name}} PROPERTIES TIMEOUT 300)
  endforeach()
endif()
