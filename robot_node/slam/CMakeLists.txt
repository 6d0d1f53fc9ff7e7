# sensornet_slam: grid FastSLAM (no DDS). robot_node, the scenario runner and the
# benchmarks run this library.
add_library(sensornet_slam STATIC
  particle_map.cpp scan_matcher.cpp motion_model.cpp resampling.cpp scan_preprocess.cpp
  parallel_for.cpp sensor_evidence.cpp fastslam.cpp)
target_include_directories(sensornet_slam PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sensornet_slam PUBLIC sensornet_mapping Threads::Threads)
sensornet_warnings(sensornet_slam)
