# sensornet_config: strict YAML for options structs (errors name file and key).
add_library(sensornet_config STATIC src/config_node.cpp src/dds_section.cpp)
target_include_directories(sensornet_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_config PUBLIC yaml-cpp)
sensornet_warnings(sensornet_config)
