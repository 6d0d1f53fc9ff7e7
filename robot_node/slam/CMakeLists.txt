# sensornet_slam: grid FastSLAM (no DDS). robot_node, the scenario runner and the
# benchmarks run this library.
add_library(sensornet_slam STATIC
  src/particle_map.cpp src/scan_matcher.cpp src/motion_model.cpp src/resampling.cpp
  src/scan_preprocess.cpp src/sensor_evidence.cpp src/fastslam.cpp)
target_include_directories(sensornet_slam PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_slam PUBLIC sensornet_mapping sensornet_geometry sensornet_parallel)
sensornet_warnings(sensornet_slam)
