# Registration (common/registration): ICP refinement, the global search, and PCL's
# backend where PCL was found. The csm protocol tests read SENSORNET_DATA_DIR/icp.
sensornet_test(icp_test point_grid_index_test.cpp icp_synthetic_test.cpp icp_csm_protocol_test.cpp)
find_package(ZLIB REQUIRED)
target_link_libraries(icp_test PRIVATE sensornet_registration sensornet_logs ZLIB::ZLIB)
target_compile_definitions(icp_test PRIVATE SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}")

sensornet_test(global_search_test global_search_test.cpp score_profile_test.cpp
  match_covariance_test.cpp)
target_link_libraries(global_search_test PRIVATE sensornet_registration sensornet_sensor_node
                      sensornet_sim sensornet_worlds sensornet_logs)
target_compile_definitions(global_search_test PRIVATE SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}")

if(TARGET sensornet_registration_pcl)
  sensornet_test(pcl_icp_test pcl_icp_test.cpp)
  target_link_libraries(pcl_icp_test PRIVATE sensornet_registration_pcl sensornet_logs)
  target_compile_definitions(pcl_icp_test PRIVATE SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}")
endif()
