# sensornet-ros2 (tools/ros2): ROS 2 on the wire, read back by ROS 2's names and types on both
# vendors and decoded with ROS's own message definitions (the mcap_npm fixture installs the
# npm packages; without npm that part skips).
find_package(nlohmann_json REQUIRED)
sensornet_cli_tests(sensornet-ros2)
sensornet_test(ros2_wire_test ros2_wire_test.cpp FIXTURES mcap_npm)
target_link_libraries(ros2_wire_test PRIVATE sensornet_dds sensornet_ros2_topics sensornet_viz
  nlohmann_json::nlohmann_json)
target_compile_definitions(ros2_wire_test PRIVATE
  SENSORNET_ROS2="$<TARGET_FILE:sensornet-ros2>"
  SENSORNET_CHECK_ROS2_JS="${CMAKE_CURRENT_SOURCE_DIR}/js/check_ros2.cjs"
  SENSORNET_NPM_DIR="${PROJECT_BINARY_DIR}/npm"
  SENSORNET_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(ros2_wire_test sensornet-ros2)
