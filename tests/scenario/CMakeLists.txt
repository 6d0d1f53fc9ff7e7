# Scenario files: the committed scenarios (deploy/scenarios) load, validate and place their
# sensors sensibly; errors name the key or the sensor; the rooms-loop world regenerates.
sensornet_test(scenario_spec_test scenario_spec_test.cpp)
target_link_libraries(scenario_spec_test PRIVATE sensornet_scenario_spec sensornet_mapio)
target_compile_definitions(scenario_spec_test PRIVATE
  SENSORNET_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")

# Generated placements (sensornet-scenario --generate): checked against the world
# independently of the generator, spread, seeded, written files load.
sensornet_test(sensor_placement_test sensor_placement_test.cpp)
target_link_libraries(sensor_placement_test PRIVATE sensornet_scenario_spec)
target_compile_definitions(sensor_placement_test PRIVATE
  SENSORNET_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")

# The binary: --generate writes a scenario that then runs (30 simulated s of the rooms
# loop; how well its sensors lock is issue 13's measure, not this test's).
add_test(NAME scenario.generate_then_run
  COMMAND sh -c "set -e; d='${CMAKE_CURRENT_BINARY_DIR}/generated'; rm -rf \"$d\"; mkdir -p \"$d\"; '$<TARGET_FILE:sensornet-scenario>' '${PROJECT_SOURCE_DIR}/deploy/scenarios/rooms-loop.yaml' --generate \"$d/rooms.yaml\" --sensors 3 --seed 2; test \"$(grep -c 'id: g0' \"$d/rooms.yaml\")\" = 3; test ! -e \"$d/rooms.yaml.partial\"; '$<TARGET_FILE:sensornet-scenario>' \"$d/rooms.yaml\" --out \"$d/run\" --end-time 30 --quiet; test \"$(grep -c '^g0' \"$d/run/sensors.csv\")\" = 3")
set_tests_properties(scenario.generate_then_run PROPERTIES TIMEOUT 120)

# Issue 13's hard rule on generated scenarios where fusion's old acceptance locked sensors
# in the wrong place (docs/benchmarks.md): Freiburg 101 seed 2 (two, 28.9 m and 9.3 m
# off), Örebro seed 2 (one, 10.5 m off) and the mirrored Freiburg 101 seed 3 (g05-wall
# 82 m off, in the mirror wing) now end with none wrong.
foreach(case "freiburg-101;12;2;7" "orebro;10;2;6" "freiburg-101-mirrored;12;3;8")
  list(GET case 0 template)
  list(GET case 1 sensors)
  list(GET case 2 seed)
  list(GET case 3 min_locked)
  add_test(NAME scenario.generated_${template}_s${seed}_locks_nothing_wrong
    COMMAND ${CMAKE_COMMAND} -DBIN=$<TARGET_FILE:sensornet-scenario>
            -DTEMPLATE=${PROJECT_SOURCE_DIR}/deploy/scenarios/templates/${template}.yaml
            -DSENSORS=${sensors} -DSEED=${seed} -DMIN_LOCKED=${min_locked}
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated-${template}-s${seed}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_generated.cmake)
  set_tests_properties(scenario.generated_${template}_s${seed}_locks_nothing_wrong
    PROPERTIES TIMEOUT 600)
endforeach()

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

# The deterministic input of the offline chain: the rooms loop recorded twice with
# --record must be the same bytes (fixture offline_recording for robot_node's and
# fusion_server's offline tests).
add_test(NAME scenario.record_rooms_loop
  COMMAND sh -c "rm -rf '${SENSORNET_OFFLINE_DIR}' && mkdir -p '${SENSORNET_OFFLINE_DIR}' && for f in rooms rooms_again; do '$<TARGET_FILE:sensornet-scenario>' '${PROJECT_SOURCE_DIR}/deploy/scenarios/rooms-loop.yaml' --quiet --out '${SENSORNET_OFFLINE_DIR}/scenario_'$f --record '${SENSORNET_OFFLINE_DIR}/'$f.mcap > /dev/null || exit 1; done && cmp '${SENSORNET_OFFLINE_DIR}/rooms.mcap' '${SENSORNET_OFFLINE_DIR}/rooms_again.mcap'")
set_tests_properties(scenario.record_rooms_loop PROPERTIES FIXTURES_SETUP offline_recording
  TIMEOUT 300)

# sensornet-scenario stopped by SIGINT mid-run: exit 130 and complete outputs (issue 17).
find_package(nlohmann_json REQUIRED)
sensornet_test(scenario_outputs_test scenario_outputs_test.cpp)
target_link_libraries(scenario_outputs_test PRIVATE sensornet_io sensornet_mapping
  sensornet_recording nlohmann_json::nlohmann_json)
target_compile_definitions(scenario_outputs_test PRIVATE
  SENSORNET_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios"
  SENSORNET_SCENARIO_BIN="$<TARGET_FILE:sensornet-scenario>"
  SENSORNET_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/outputs_test")
add_dependencies(scenario_outputs_test sensornet-scenario)
