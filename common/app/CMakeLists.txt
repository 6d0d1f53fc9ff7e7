# sensornet_app: what every binary shares (command line, config, signals, logging, exit codes;
# run_node() is the main() of every node).
add_library(sensornet_app STATIC src/shutdown.cpp src/logging.cpp src/run_node.cpp)
target_include_directories(sensornet_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_app PUBLIC sensornet_dds sensornet_config CLI11::CLI11
  spdlog::spdlog Threads::Threads)
sensornet_warnings(sensornet_app)
