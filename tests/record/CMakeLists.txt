# Recording and replay (tools/record).
# record.demo_replay: one live demo (deploy/demo.sh, shortened) and three replays of its
# recording, in one process (the live run is the suite's set-up). Minutes, and both cores:
# it runs alone, since a starved live run would lose samples and prove nothing.
add_executable(demo_replay_test demo_replay_test.cpp)
target_link_libraries(demo_replay_test PRIVATE sensornet_test_support sensornet_fusion sensornet_mcap
  sensornet_mapio
  GTest::gtest_main)
sensornet_warnings(demo_replay_test)
target_compile_definitions(demo_replay_test PRIVATE
  SENSORNET_DEMO_SH="${PROJECT_SOURCE_DIR}/deploy/demo.sh"
  SENSORNET_BUILD_DIR="${PROJECT_BINARY_DIR}"
  SENSORNET_REPLAY="$<TARGET_FILE:sensornet-replay>"
  SENSORNET_FUSION_SERVER="$<TARGET_FILE:fusion_server>"
  SENSORNET_ROBOT_NODE="$<TARGET_FILE:robot_node>"
  SENSORNET_CHECK_VIZ_JS="${PROJECT_SOURCE_DIR}/tests/viz/js/check_viz.cjs"
  SENSORNET_NPM_DIR="${PROJECT_BINARY_DIR}/npm")
add_dependencies(demo_replay_test sensornet-replay sensornet-record fusion_server robot_node
  sensor_node sensornet-sim-robot sensornet-info sensornet-bridge)
add_test(NAME record.demo_replay COMMAND demo_replay_test)
set_tests_properties(record.demo_replay PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE LABELS record
  FIXTURES_REQUIRED mcap_npm)

sensornet_cli_tests(sensornet-record sensornet-replay)

sensornet_test(record_replay_tools_test record_replay_tools_test.cpp)
target_link_libraries(record_replay_tools_test PRIVATE sensornet_record)

# Recordings without their ending or with a damaged chunk (issue 17): RecordingReader's counts,
# and sensornet-replay and fusion_server --input over them (the binaries run).
sensornet_test(damaged_recording_test damaged_recording_test.cpp)
target_link_libraries(damaged_recording_test PRIVATE sensornet_recording)
target_compile_definitions(damaged_recording_test PRIVATE
  SENSORNET_REPLAY="$<TARGET_FILE:sensornet-replay>"
  SENSORNET_FUSION_SERVER="$<TARGET_FILE:fusion_server>")
add_dependencies(damaged_recording_test sensornet-replay fusion_server)
