# sensornet-bridge (tools/bridge): the live Foxglove WebSocket server, with the npm client
# Foxglove itself uses (the mcap_npm fixture installs it; without npm the tests skip).
find_package(nlohmann_json REQUIRED)
sensornet_cli_tests(sensornet-bridge)
add_executable(bridge_live_test bridge_live_test.cpp)
target_link_libraries(bridge_live_test PRIVATE sensornet_test_support sensornet_dds
  nlohmann_json::nlohmann_json GTest::gtest_main)
sensornet_warnings(bridge_live_test)
target_compile_definitions(bridge_live_test PRIVATE
  SENSORNET_BRIDGE="$<TARGET_FILE:sensornet-bridge>"
  SENSORNET_WS_CHECK_JS="${CMAKE_CURRENT_SOURCE_DIR}/js/ws_check.cjs"
  SENSORNET_NPM_DIR="${PROJECT_BINARY_DIR}/npm")
add_dependencies(bridge_live_test sensornet-bridge)
gtest_discover_tests(bridge_live_test DISCOVERY_TIMEOUT 30
  PROPERTIES FIXTURES_REQUIRED mcap_npm TIMEOUT 180)
