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

sensornet_test(foxglove_server_http_test foxglove_server_http_test.cpp)
target_link_libraries(foxglove_server_http_test PRIVATE sensornet_web_page)

# The browser page in headless Chromium (Debian's chromium; playwright-core from the mcap_npm
# fixture's packages). Without either it skips and says why.
add_executable(bridge_page_test bridge_page_test.cpp)
target_link_libraries(bridge_page_test PRIVATE sensornet_test_support sensornet_dds
  nlohmann_json::nlohmann_json GTest::gtest_main)
sensornet_warnings(bridge_page_test)
target_compile_definitions(bridge_page_test PRIVATE
  SENSORNET_BRIDGE="$<TARGET_FILE:sensornet-bridge>"
  SENSORNET_PAGE_CHECK_JS="${CMAKE_CURRENT_SOURCE_DIR}/js/page_check.cjs"
  SENSORNET_NPM_DIR="${PROJECT_BINARY_DIR}/npm"
  SENSORNET_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(bridge_page_test sensornet-bridge)
gtest_discover_tests(bridge_page_test DISCOVERY_TIMEOUT 30
  PROPERTIES FIXTURES_REQUIRED mcap_npm TIMEOUT 240)
