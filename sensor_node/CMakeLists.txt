# sensornet_sensor_core: the sensor's own pipeline (local map, motion), no DDS. The
# scenario runner and the tests use it as the node does.
add_library(sensornet_sensor_core STATIC local_mapper.cpp motion_detector.cpp sensor_node_options.cpp)
target_include_directories(sensornet_sensor_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sensornet_sensor_core PUBLIC sensornet_mapping sensornet_config)
sensornet_warnings(sensornet_sensor_core)

# The binary: must stay lean enough for a Pi (no OpenCV, no PCL on its link line;
# map files are PGM only through sensornet_mapfiles).
add_executable(sensor_node main.cpp sensor_node.cpp source_factory.cpp)
target_link_libraries(sensor_node PRIVATE sensornet_sensor_core sensornet_dds sensornet_app
  sensornet_lidar sensornet_logs sensornet_sim sensornet_worlds sensornet_mapfiles CLI11::CLI11)
sensornet_warnings(sensor_node)
install(TARGETS sensor_node RUNTIME DESTINATION bin)
