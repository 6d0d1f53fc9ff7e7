# ICP refinement tests. The csm protocol test reads SENSORNET_DATA_DIR/icp.
sensornet_test(icp_test point_grid_index_test.cpp icp_synthetic_test.cpp icp_csm_protocol_test.cpp)
find_package(ZLIB REQUIRED)
target_link_libraries(icp_test PRIVATE sensornet_icp sensornet_logs ZLIB::ZLIB)
target_compile_definitions(icp_test PRIVATE SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}")
