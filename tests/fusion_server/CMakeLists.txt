
sensornet_test(fusion_server_options_test options_test.cpp)
target_link_libraries(fusion_server_options_test PRIVATE sensornet_fusion_server)
target_compile_definitions(fusion_server_options_test PRIVATE
  SENSORNET_CONFIG_DIR="${PROJECT_SOURCE_DIR}/deploy/config")

sensornet_test(newest_by_key_test newest_by_key_test.cpp)
target_link_libraries(newest_by_key_test PRIVATE sensornet_fusion_server)

sensornet_test(fusion_server_live_test fusion_server_live_test.cpp)
target_link_libraries(fusion_server_live_test PRIVATE sensornet_robot_sim)
target_compile_definitions(fusion_server_live_test PRIVATE
  SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}"
  SENSORNET_FUSION_SERVER="$<TARGET_FILE:fusion_server>"
  SENSORNET_ROBOT_NODE="$<TARGET_FILE:robot_node>"
  SENSORNET_SIM_ROBOT="$<TARGET_FILE:sensornet-sim-robot>"
  SENSORNET_SENSOR_NODE="$<TARGET_FILE:sensor_node>")
add_dependencies(fusion_server_live_test fusion_server robot_node sensornet-sim-robot sensor_node)

sensornet_cli_tests(fusion_server)

# Over recordings: fusion_server.offline_runs runs `fusion_server --input` twice over
# the scenario recording and robot_node's robot.mcap (fixtures offline_recording and
# offline_robot); the test cases compare the runs with each other, the estimates with the
# truth, fusion.mcap with what the live node publishes, every output with
# tests/golden/offline_rooms_loop.txt, and feed bad inputs.
add_test(NAME fusion_server.offline_runs
  COMMAND sh -c "rm -rf '${SENSORNET_OFFLINE_DIR}/fusion_a' '${SENSORNET_OFFLINE_DIR}/fusion_b' && for run in a b; do '$<TARGET_FILE:fusion_server>' --input '${SENSORNET_OFFLINE_DIR}/rooms.mcap' --input '${SENSORNET_OFFLINE_DIR}/robot_a/robot.mcap' --out '${SENSORNET_OFFLINE_DIR}/fusion_'$run --quiet --log-level warn || exit 1; done")
set_tests_properties(fusion_server.offline_runs PROPERTIES
  FIXTURES_SETUP offline_fusion FIXTURES_REQUIRED "offline_recording;offline_robot" TIMEOUT 300)
sensornet_test(fusion_server_offline_test fusion_server_offline_test.cpp FIXTURES offline_fusion)
target_link_libraries(fusion_server_offline_test PRIVATE sensornet_recording sensornet_mcap
  sensornet_scenario_spec)
target_compile_definitions(fusion_server_offline_test PRIVATE
  SENSORNET_OFFLINE_DIR="${SENSORNET_OFFLINE_DIR}"
  SENSORNET_FUSION_SERVER="$<TARGET_FILE:fusion_server>"
  SENSORNET_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios"
  SENSORNET_GOLDEN_FILE="${PROJECT_SOURCE_DIR}/tests/golden/offline_rooms_loop.txt"
  SENSORNET_NO_NETWORK="$<TARGET_FILE:sensornet_no_network>")
add_dependencies(fusion_server_offline_test fusion_server sensornet_no_network)

sensornet_test(fusion_driver_test fusion_driver_test.cpp)
target_link_libraries(fusion_driver_test PRIVATE sensornet_fusion_server)

# fusion_server over recordings stopped by SIGTERM mid-run: exit 143 and complete outputs
# (issue 17). Makes its own input (sensornet-scenario --record, robot_node --input).
sensornet_test(fusion_server_outputs_test fusion_server_outputs_test.cpp)
target_link_libraries(fusion_server_outputs_test PRIVATE sensornet_io sensornet_mapping
  sensornet_recording)
target_compile_definitions(fusion_server_outputs_test PRIVATE
  SENSORNET_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios"
  SENSORNET_SCENARIO_BIN="$<TARGET_FILE:sensornet-scenario>"
  SENSORNET_ROBOT_NODE="$<TARGET_FILE:robot_node>"
  SENSORNET_FUSION_SERVER="$<TARGET_FILE:fusion_server>"
  SENSORNET_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/outputs_test")
add_dependencies(fusion_server_outputs_test fusion_server robot_node sensornet-scenario)

# FusionDriver with map joining (robot_node's graph and submaps, fusion.joining).
sensornet_test(fusion_driver_joining_test fusion_driver_joining_test.cpp)
target_include_directories(fusion_driver_joining_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/fusion)
target_link_libraries(fusion_driver_joining_test PRIVATE sensornet_fusion_server sensornet_fusion
  sensornet_sensor_node sensornet_sim sensornet_worlds sensornet_logs)
target_compile_definitions(fusion_driver_joining_test PRIVATE SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}")

# fusion_server live with map joining: the test publishes a robot's graph and submaps
# (fusion_server joins late), fusion_server publishes the sensor at its joint pose.
sensornet_test(fusion_server_joining_live_test fusion_server_joining_live_test.cpp)
target_include_directories(fusion_server_joining_live_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/fusion)
target_link_libraries(fusion_server_joining_live_test PRIVATE sensornet_fusion
  sensornet_sensor_node sensornet_sim sensornet_worlds sensornet_logs)
target_compile_definitions(fusion_server_joining_live_test PRIVATE
  SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}"
  SENSORNET_FUSION_SERVER="$<TARGET_FILE:fusion_server>")
add_dependencies(fusion_server_joining_live_test fusion_server)
