
sensornet_test(sensor_local_mapper_test local_mapper_test.cpp)
target_link_libraries(sensor_local_mapper_test PRIVATE sensornet_sensor_node sensornet_sim sensornet_worlds)
target_compile_definitions(sensor_local_mapper_test PRIVATE SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}")

sensornet_test(sensor_node_options_test options_test.cpp)
target_link_libraries(sensor_node_options_test PRIVATE sensornet_sensor_node sensornet_app)
target_compile_definitions(sensor_node_options_test PRIVATE SENSORNET_CONFIG_DIR="${PROJECT_SOURCE_DIR}/deploy/config")

sensornet_test(sensor_node_dds_test sensor_node_dds_test.cpp)
target_link_libraries(sensor_node_dds_test PRIVATE sensornet_worlds)
target_compile_definitions(sensor_node_dds_test PRIVATE SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}"
  SENSORNET_SENSOR_NODE="$<TARGET_FILE:sensor_node>")
add_dependencies(sensor_node_dds_test sensor_node)

sensornet_cli_tests(sensor_node)

# It must run on a Pi: no OpenCV or PCL among the libraries it loads.
add_test(NAME sensor_node.links_no_opencv_or_pcl
  COMMAND sh -c "ldd '$<TARGET_FILE:sensor_node>' | grep -Ei 'opencv|libpcl' && exit 1 || exit 0")

sensornet_test(motion_detector_test motion_detector_test.cpp)
target_link_libraries(motion_detector_test PRIVATE sensornet_sensor_node)
