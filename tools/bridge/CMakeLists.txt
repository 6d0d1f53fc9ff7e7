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

# The browser page, embedded (cmake/embed_files.cmake): a changed file under web/ rebuilds it.
file(GLOB _web_files CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/web
  ${CMAKE_CURRENT_SOURCE_DIR}/web/*)
list(SORT _web_files)
set(_web_paths "")
foreach(name ${_web_files})
  list(APPEND _web_paths ${CMAKE_CURRENT_SOURCE_DIR}/web/${name})
endforeach()
set(_web_cpp ${CMAKE_CURRENT_BINARY_DIR}/web_page_files.cpp)
add_custom_command(
  OUTPUT ${_web_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${_web_cpp} -DBASE=${CMAKE_CURRENT_SOURCE_DIR}/web
    "-DFILES=${_web_files}" -DNAMESPACE=sensornet::bridge -DFUNCTION=embedded_web_page
    -DHEADER=sensornet/bridge/web_page.hpp -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${_web_paths} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "embedding the bridge's browser page"
  VERBATIM)
add_library(sensornet_web_page STATIC src/web_page.cpp ${_web_cpp})
target_link_libraries(sensornet_web_page PUBLIC sensornet_foxglove_server)
sensornet_warnings(sensornet_web_page)

add_library(sensornet_bridge STATIC src/bridge.cpp)
target_link_libraries(sensornet_bridge PUBLIC sensornet_foxglove_server sensornet_viz
  sensornet_recording sensornet_dds)
sensornet_warnings(sensornet_bridge)

add_executable(sensornet-bridge bridge_main.cpp)
target_link_libraries(sensornet-bridge PRIVATE sensornet_bridge sensornet_web_page sensornet_app
  CLI11::CLI11
  spdlog::spdlog)
sensornet_warnings(sensornet-bridge)
install(TARGETS sensornet-bridge RUNTIME DESTINATION bin)
