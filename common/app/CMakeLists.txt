# sensornet_app: what every binary shares (command line, config, signals, logging, exit codes;
# run_node() is the main() of every node).
# sensornet_app_logging: the log format alone, for tools that use no DDS (sensornet-pki).
add_library(sensornet_app_logging STATIC src/logging.cpp)
target_include_directories(sensornet_app_logging PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_app_logging PUBLIC spdlog::spdlog)
sensornet_warnings(sensornet_app_logging)

add_library(sensornet_app STATIC src/shutdown.cpp src/run_node.cpp)
target_include_directories(sensornet_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_app PUBLIC sensornet_app_logging sensornet_dds sensornet_config
  CLI11::CLI11 spdlog::spdlog Threads::Threads)
sensornet_warnings(sensornet_app)
target_link_libraries(sensornet_app PUBLIC sensornet_app_teardown)

# sensornet_app_teardown: the bound on a node's DDS teardown (no DDS itself).
add_library(sensornet_app_teardown STATIC src/teardown_watchdog.cpp)
target_include_directories(sensornet_app_teardown PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_app_teardown PUBLIC Threads::Threads)
sensornet_warnings(sensornet_app_teardown)
