# sensornet_fusion: fusion_server's algorithms (no DDS): registration pipeline with its quality gate, the sensor
# registry and triggers, displaced-sensor detection, map joining, the joint graph of robot
# submaps and sensors, persisted state.
add_library(sensornet_fusion STATIC
  src/registration_pipeline.cpp
  src/scan_fit.cpp
  src/scan_median.cpp
  src/field_refinement.cpp
  src/map_joiner.cpp
  src/joint_graph.cpp
  src/fusion_core.cpp
  src/fusion_state_store.cpp
  src/map_outputs.cpp
  src/map_joining.cpp)
target_include_directories(sensornet_fusion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Eigen3 REQUIRED)
target_link_libraries(sensornet_fusion
  PUBLIC sensornet_registration sensornet_mapping sensornet_messages sensornet_geometry
         sensornet_pose_graph
  PRIVATE sensornet_mapio sensornet_io sensornet_parallel yaml-cpp Eigen3::Eigen)
sensornet_warnings(sensornet_fusion)
# PCL's ICP / GICP as the alternate refinement backend, where PCL is installed.
if(TARGET sensornet_registration_pcl)
  target_link_libraries(sensornet_fusion PRIVATE sensornet_registration_pcl)
  target_compile_definitions(sensornet_fusion PRIVATE SENSORNET_HAVE_PCL)
endif()
