# CARMEN log reader tests. The real logs are read from data/carmen (relative to
# the project root); they fail when it is missing.
find_package(ZLIB REQUIRED)

sensornet_test(logs_carmen_test carmen_reader_test.cpp log_lidar_source_test.cpp)
target_link_libraries(logs_carmen_test PRIVATE sensornet_logs ZLIB::ZLIB)
target_compile_definitions(logs_carmen_test PRIVATE
  SENSORNET_CARMEN_DIR="${SENSORNET_DATA_DIR}/carmen")
