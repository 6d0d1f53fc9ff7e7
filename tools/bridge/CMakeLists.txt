# sensornet-bridge: the DDS domain served to Foxglove / Lichtblick over the Foxglove WebSocket
# protocol (Boost.Beast), with the visualisation channels of docs/foxglove.md.
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
add_library(sensornet_foxglove_server STATIC src/foxglove_server.cpp)
target_include_directories(sensornet_foxglove_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_foxglove_server PUBLIC Threads::Threads
  PRIVATE Boost::headers nlohmann_json::nlohmann_json spdlog::spdlog)
sensornet_warnings(sensornet_foxglove_server)

add_library(sensornet_bridge STATIC src/bridge.cpp)
target_link_libraries(sensornet_bridge PUBLIC sensornet_foxglove_server sensornet_viz
  sensornet_recording sensornet_dds)
sensornet_warnings(sensornet_bridge)

add_executable(sensornet-bridge bridge_main.cpp)
target_link_libraries(sensornet-bridge PRIVATE sensornet_bridge sensornet_app CLI11::CLI11
  spdlog::spdlog)
sensornet_warnings(sensornet-bridge)
