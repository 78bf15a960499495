# Runs cfmpc_scenario on a 6 s cut of a scenario and checks that it exits 0 and writes its files.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${RUNNER} ${SCENARIO} --out ${OUT} --set duration=6.0 --set reference.segments.1.end=5.0
                        --set reference.segments.2.start=5.0 --set reference.segments.2.end=6.0
                RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE errors)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "cfmpc_scenario exited with ${result}:\n${output}\n${errors}")
endif()
foreach(f log.csv summary.json plots.gp solve_time_histogram.dat)
  if(NOT EXISTS ${OUT}/${f})
    message(FATAL_ERROR "cfmpc_scenario did not write ${OUT}/${f}")
  endif()
endforeach()
file(READ ${OUT}/summary.json summary)
if(NOT summary MATCHES "\"max_contact_force_N\": [0-9]")
  message(FATAL_ERROR "summary.json has no max_contact_force_N:\n${summary}")
endif()
