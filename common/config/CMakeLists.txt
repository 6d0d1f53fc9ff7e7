# sensornet_config: strict YAML for options structs (errors name file and key), and the
# checks and readers (one_of, resolve, read_pose, ...) every options parser shares.
add_library(sensornet_config STATIC src/config_node.cpp src/dds_section.cpp src/checks.cpp)
target_include_directories(sensornet_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_config PUBLIC yaml-cpp sensornet_messages)
sensornet_warnings(sensornet_config)
