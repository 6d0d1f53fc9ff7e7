# MCAP format layer (common/mcap): suites are named Mcap* (`ctest -R Mcap`).
sensornet_test(mcap_test mcap_test.cpp mcap_damage_test.cpp)
target_link_libraries(mcap_test PRIVATE sensornet_mcap)

sensornet_cli_tests(sensornet-info)

# The independent reader check with @mcap/core: the fixture installs the npm packages into the
# build tree (a warning, not a failure, when npm is missing or offline; the tests then skip).
find_package(nlohmann_json REQUIRED)
set(SENSORNET_NPM_DIR ${PROJECT_BINARY_DIR}/npm)
add_test(NAME mcap_npm_setup
  COMMAND ${PROJECT_SOURCE_DIR}/deploy/install-npm-deps.sh --optional ${SENSORNET_NPM_DIR})
set_tests_properties(mcap_npm_setup PROPERTIES FIXTURES_SETUP mcap_npm TIMEOUT 600)
add_executable(mcap_node_reader_test node_reader_test.cpp)
target_link_libraries(mcap_node_reader_test PRIVATE sensornet_mcap sensornet_record
  sensornet_test_support nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(mcap_node_reader_test PRIVATE
  SENSORNET_NPM_DIR="${SENSORNET_NPM_DIR}"
  SENSORNET_MCAP_JS="${PROJECT_SOURCE_DIR}/tests/mcap/js/read_mcap.cjs"
  SENSORNET_MCAP_WRITE_JS="${PROJECT_SOURCE_DIR}/tests/mcap/js/write_mcap.cjs")
sensornet_warnings(mcap_node_reader_test)
gtest_discover_tests(mcap_node_reader_test DISCOVERY_TIMEOUT 30
  PROPERTIES FIXTURES_REQUIRED mcap_npm TIMEOUT 180)

sensornet_test(mcap_info_cli_test info_cli_test.cpp)
target_link_libraries(mcap_info_cli_test PRIVATE sensornet_mcap)
target_compile_definitions(mcap_info_cli_test PRIVATE
  SENSORNET_INFO_BINARY="$<TARGET_FILE:sensornet-info>")
add_dependencies(mcap_info_cli_test sensornet-info)
