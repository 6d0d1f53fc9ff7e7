# common/viz: the ROS 2 / Foxglove visualisation channels (docs/foxglove.md).
sensornet_test(viz_test viz_test.cpp)
target_link_libraries(viz_test PRIVATE sensornet_viz sensornet_dds_tables)
sensornet_cli_tests(sensornet-viz)
find_package(nlohmann_json REQUIRED)
sensornet_test(viz_layout_test layout_test.cpp)
target_link_libraries(viz_layout_test PRIVATE sensornet_viz sensornet_dds_tables
  nlohmann_json::nlohmann_json)
target_compile_definitions(viz_layout_test PRIVATE SENSORNET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
