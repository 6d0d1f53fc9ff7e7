# sensornet-bridge (tools/bridge): the live Foxglove WebSocket server, with the npm client
# Foxglove itself uses, and its browser page in headless Chromium (Debian's chromium,
# playwright-core). The mcap_npm fixture installs the npm packages; without them, or without
# chromium, the tests skip and say why.
find_package(nlohmann_json REQUIRED)
sensornet_cli_tests(sensornet-bridge)
foreach(name bridge_live_test bridge_page_test)
  sensornet_test(${name} ${name}.cpp FIXTURES mcap_npm)
  target_link_libraries(${name} PRIVATE sensornet_dds nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE
    SENSORNET_BRIDGE="$<TARGET_FILE:sensornet-bridge>"
    SENSORNET_WS_CHECK_JS="${CMAKE_CURRENT_SOURCE_DIR}/js/ws_check.cjs"
    SENSORNET_PAGE_CHECK_JS="${CMAKE_CURRENT_SOURCE_DIR}/js/page_check.cjs"
    SENSORNET_NPM_DIR="${PROJECT_BINARY_DIR}/npm"
    SENSORNET_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}")
  add_dependencies(${name} sensornet-bridge)
endforeach()

sensornet_test(foxglove_server_http_test foxglove_server_http_test.cpp)
target_link_libraries(foxglove_server_http_test PRIVATE sensornet_web_page
  nlohmann_json::nlohmann_json)
