# A generated scenario end to end, held to issue 13's hard rule: sensornet-scenario
# --generate places SENSORS sensors on TEMPLATE's world with SEED, the scenario runs, and
# no sensor may end locked more than 0.3 m or 5 deg from its true pose. At least
# MIN_LOCKED must be locked (a run that locks nothing would pass the rule).
#   cmake -DBIN=... -DTEMPLATE=... -DSENSORS=N -DSEED=S -DMIN_LOCKED=M -DOUT=DIR -P this
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND ${BIN} ${TEMPLATE} --generate ${OUT}/scenario.yaml --sensors ${SENSORS}
                        --seed ${SEED}
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "--generate failed (${rc}): ${err}")
endif()
execute_process(COMMAND ${BIN} ${OUT}/scenario.yaml --quiet --out ${OUT}/run
                RESULT_VARIABLE rc OUTPUT_VARIABLE table ERROR_VARIABLE err)
message("${table}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sensornet-scenario failed (${rc}): ${err}")
endif()
file(READ ${OUT}/run/summary.json summary)
string(JSON n LENGTH "${summary}" sensors)
math(EXPR last "${n} - 1")
set(locked 0)
set(wrong "")
foreach(i RANGE ${last})
  string(JSON state GET "${summary}" sensors ${i} state)
  if(NOT state STREQUAL "locked")
    continue()
  endif()
  math(EXPR locked "${locked} + 1")
  string(JSON id GET "${summary}" sensors ${i} id)
  string(JSON e GET "${summary}" sensors ${i} position_error_m)
  string(JSON h GET "${summary}" sensors ${i} heading_error_deg)
  if(e GREATER 0.3 OR h GREATER 5)
    string(APPEND wrong " ${id} (${e} m, ${h} deg)")
  endif()
endforeach()
message("${locked} of ${n} locked")
if(NOT wrong STREQUAL "")
  message(FATAL_ERROR "locked in the wrong place:${wrong}")
endif()
if(locked LESS MIN_LOCKED)
  message(FATAL_ERROR "only ${locked} of ${n} locked, expected at least ${MIN_LOCKED}")
endif()
