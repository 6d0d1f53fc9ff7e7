# common/viz: the ROS 2 / Foxglove visualisation channels (docs/foxglove.md).
sensornet_test(viz_test viz_test.cpp)
target_link_libraries(viz_test PRIVATE sensornet_viz sensornet_dds_tables)
sensornet_cli_tests(sensornet-viz)
find_package(nlohmann_json REQUIRED)
sensornet_test(viz_layout_test layout_test.cpp)
target_link_libraries(viz_layout_test PRIVATE sensornet_viz sensornet_dds_tables
  nlohmann_json::nlohmann_json)
target_compile_definitions(viz_layout_test PRIVATE SENSORNET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The independent decode (issue 14): needs the offline chain's recordings and the npm packages
# (the mcap_npm fixture of tests/mcap installs them; without npm the check is skipped).
add_test(NAME viz.foxglove_decode
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_viz.sh $<TARGET_FILE:sensornet-viz>
    ${PROJECT_BINARY_DIR}/npm ${SENSORNET_OFFLINE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/decode)
set_tests_properties(viz.foxglove_decode PROPERTIES
  FIXTURES_REQUIRED "offline_fusion;mcap_npm" SKIP_RETURN_CODE 77 TIMEOUT 300)
