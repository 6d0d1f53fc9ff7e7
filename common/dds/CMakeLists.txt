# sensornet_dds: the vendor-neutral DDS API (participant, typed readers and writers, QoS
# profiles, the topic table), with both vendors' backends built in and chosen at run time.

# One library per vendor backend: the two generators' headers share file names, so each
# backend sees only its own generated folder.
add_library(sensornet_dds_fastdds STATIC src/fastdds/convert.cpp src/fastdds/participant.cpp)
target_include_directories(sensornet_dds_fastdds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_dds_fastdds PUBLIC sensornet_messages PRIVATE sensornet_idl_fastdds)
sensornet_warnings(sensornet_dds_fastdds)

add_library(sensornet_dds_cyclone STATIC src/cyclone/convert.cpp src/cyclone/participant.cpp
  src/cyclone/serialized_type.cpp)
target_include_directories(sensornet_dds_cyclone PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_dds_cyclone PUBLIC sensornet_messages PRIVATE sensornet_idl_cyclone)
sensornet_warnings(sensornet_dds_cyclone)

# sensornet_dds_tables: the topic types' ids, the QoS of each kind, the topic table. No vendor
# header, no DDS library: recordings and offline runs use them too.
add_library(sensornet_dds_tables STATIC src/qos.cpp src/type_id.cpp)
target_include_directories(sensornet_dds_tables PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_dds_tables PUBLIC sensornet_messages)
sensornet_warnings(sensornet_dds_tables)

add_library(sensornet_dds STATIC src/vendor.cpp src/dispatcher.cpp src/participant.cpp
  src/path_mtu.cpp src/security.cpp)
target_link_libraries(sensornet_dds
  PUBLIC sensornet_messages sensornet_dds_tables Threads::Threads
  PRIVATE sensornet_dds_fastdds sensornet_dds_cyclone)
sensornet_warnings(sensornet_dds)
