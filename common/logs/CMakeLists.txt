# sensornet_logs: CARMEN log readers (plain and gzip) and a LidarSource over a log.
# No DDS: runs on the sensor node too.
find_package(ZLIB REQUIRED)

add_library(sensornet_logs STATIC src/carmen_reader.cpp src/log_lidar_source.cpp)
# lidar_source.hpp is header-only; its folder is used directly so this library does not
# depend on the Hokuyo driver target.
target_include_directories(sensornet_logs PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/common/lidar/include)
target_link_libraries(sensornet_logs PUBLIC sensornet_messages PRIVATE ZLIB::ZLIB)
sensornet_warnings(sensornet_logs)
