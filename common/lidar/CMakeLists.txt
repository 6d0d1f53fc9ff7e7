# sensornet_lidar: Hokuyo SCIP 2.0 driver (termios serial port, protocol codec, LidarSource).
# No DDS inside; runs on a Raspberry Pi.
add_library(sensornet_lidar STATIC
  src/serial_port.cpp
  src/scip_codec.cpp
  src/hokuyo_scip.cpp)
target_include_directories(sensornet_lidar PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_lidar PUBLIC sensornet_messages)
target_compile_features(sensornet_lidar PUBLIC cxx_std_20)
sensornet_warnings(sensornet_lidar)
