# sensornet_messages: the application-side topic types (no DDS).
add_library(sensornet_messages STATIC src/messages/messages.cpp src/messages/cdr.cpp)
target_include_directories(sensornet_messages PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/generated)
target_compile_features(sensornet_messages PUBLIC cxx_std_20)
sensornet_warnings(sensornet_messages)

# One library per vendor backend: the two generators' headers share file names,
# so each backend sees only its own generated folder.
add_library(sensornet_dds_fastdds STATIC
  src/dds/fastdds/convert.cpp src/dds/fastdds/participant.cpp)
target_link_libraries(sensornet_dds_fastdds PUBLIC sensornet_messages PRIVATE sensornet_idl_fastdds)
sensornet_warnings(sensornet_dds_fastdds)

add_library(sensornet_dds_cyclone STATIC
  src/dds/cyclone/convert.cpp src/dds/cyclone/participant.cpp)
target_link_libraries(sensornet_dds_cyclone PUBLIC sensornet_messages PRIVATE sensornet_idl_cyclone)
sensornet_warnings(sensornet_dds_cyclone)

# sensornet_dds_tables: the topic types' ids and the QoS of each kind. No vendor headers,
# no DDS library: recordings and offline runs use them too.
add_library(sensornet_dds_tables STATIC src/dds/qos.cpp src/dds/type_id.cpp)
target_link_libraries(sensornet_dds_tables PUBLIC sensornet_messages)
sensornet_warnings(sensornet_dds_tables)

# sensornet_dds: the vendor-neutral DDS API with both backends built in.
add_library(sensornet_dds STATIC
  src/dds/vendor.cpp
  src/dds/dispatcher.cpp
  src/dds/participant.cpp)
target_link_libraries(sensornet_dds
  PUBLIC sensornet_messages sensornet_dds_tables Threads::Threads
  PRIVATE sensornet_dds_fastdds sensornet_dds_cyclone)
sensornet_warnings(sensornet_dds)

# sensornet_app: what every binary shares (signals, logging). No DDS, no heavy deps.
add_library(sensornet_app STATIC src/app/shutdown.cpp src/app/logging.cpp)
target_include_directories(sensornet_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_app PUBLIC spdlog::spdlog Threads::Threads)
sensornet_warnings(sensornet_app)
target_link_libraries(sensornet_app PUBLIC sensornet_dds sensornet_config CLI11::CLI11)

add_subdirectory(config)
add_subdirectory(mapping)
add_subdirectory(lidar)
add_subdirectory(logs)
add_subdirectory(sim)
add_subdirectory(worlds)
