# fusion_server's core (no DDS): registration pipeline with its quality gate, the sensor
# registry and triggers, displaced-sensor detection, map joining, persisted state.
add_library(sensornet_fusion STATIC
  src/registration_pipeline.cpp
  src/scan_fit.cpp
  src/scan_median.cpp
  src/field_refinement.cpp
  src/map_joiner.cpp
  src/fusion_core.cpp
  src/fusion_state_store.cpp
  src/map_outputs.cpp)
target_include_directories(sensornet_fusion PUBLIC include)
find_package(Eigen3 REQUIRED)
target_link_libraries(sensornet_fusion
  PUBLIC sensornet_global_search sensornet_icp sensornet_mapping sensornet_messages
  PRIVATE sensornet_mapio yaml-cpp Eigen3::Eigen)
sensornet_warnings(sensornet_fusion)
# PCL's ICP / GICP as the alternate refinement backend, where PCL is installed.
if(TARGET sensornet_icp_pcl)
  target_link_libraries(sensornet_fusion PRIVATE sensornet_icp_pcl)
  target_compile_definitions(sensornet_fusion PRIVATE SENSORNET_HAVE_PCL)
endif()
