# Scenario files: the committed scenarios (deploy/scenarios) load, validate and place their
# sensors sensibly; errors name the key or the sensor; the rooms-loop world regenerates.
sensornet_test(scenario_spec_test scenario_spec_test.cpp)
target_link_libraries(scenario_spec_test PRIVATE sensornet_scenario_spec sensornet_mapio)
target_compile_definitions(scenario_spec_test PRIVATE
  SENSORNET_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")

# The runner: scenario (i) end to end in one process (robot FastSLAM, sensor mappers,
# fusion core), accuracy and bit-identical reruns; the sensornet-scenario binary's outputs.
sensornet_test(scenario_runner_test scenario_runner_test.cpp)
target_link_libraries(scenario_runner_test PRIVATE sensornet_scenario sensornet_mapio)
target_compile_definitions(scenario_runner_test PRIVATE
  SENSORNET_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios"
  SENSORNET_SCENARIO_BIN="$<TARGET_FILE:sensornet-scenario>")
add_dependencies(scenario_runner_test sensornet-scenario)
sensornet_cli_tests(sensornet-scenario)

# Scenario (ii) from its committed file through the binary, cut to its first 500 simulated
# seconds (the whole run takes ~3 minutes: bench/scenario/run_scenarios.sh): the contract
# files are written and no sensor that locked is wrong.
add_test(NAME scenario.intel20_first_500s
  COMMAND ${CMAKE_COMMAND} -DBIN=$<TARGET_FILE:sensornet-scenario>
          -DSCENARIO=${PROJECT_SOURCE_DIR}/deploy/scenarios/intel-20.yaml
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/intel20-500s
          -P ${CMAKE_CURRENT_SOURCE_DIR}/run_intel20.cmake)
set_tests_properties(scenario.intel20_first_500s PROPERTIES TIMEOUT 300)
