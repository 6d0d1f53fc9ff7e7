# sensornet_viz: sensornet's messages as the ROS 2 and Foxglove types that RViz2, Foxglove and
# Lichtblick draw (docs/foxglove.md): ros2msg schemas, ROS 2 CDR bytes, and the converter
# that turns a stream of raw messages into the visualisation channels. No DDS.
add_library(sensornet_viz STATIC src/ros_cdr.cpp src/ros_schemas.cpp src/ros_messages.cpp
  src/viz_converter.cpp)
target_include_directories(sensornet_viz PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_viz PUBLIC sensornet_messages sensornet_geometry
  PRIVATE sensornet_dds_tables)
sensornet_warnings(sensornet_viz)
