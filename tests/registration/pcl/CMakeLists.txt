# PCL backend tests (sensornet_icp_pcl): only when PCL was found. The csm subset reads
# SENSORNET_DATA_DIR/icp.
if(NOT TARGET sensornet_icp_pcl)
  return()
endif()
sensornet_test(pcl_icp_test pcl_icp_test.cpp)
target_include_directories(pcl_icp_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
target_link_libraries(pcl_icp_test PRIVATE sensornet_icp_pcl sensornet_icp sensornet_logs)
target_compile_definitions(pcl_icp_test PRIVATE SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}")
