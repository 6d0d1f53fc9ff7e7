# sensornet-viz: an existing recording with the ROS 2 / Foxglove visualisation channels added
# (docs/foxglove.md).
add_executable(sensornet-viz viz_main.cpp)
target_link_libraries(sensornet-viz PRIVATE sensornet_viz sensornet_recording sensornet_io
  sensornet_app CLI11::CLI11 spdlog::spdlog)
sensornet_warnings(sensornet-viz)
