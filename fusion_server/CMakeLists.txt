# sensornet_registration (global search, ICP; PCL's as an alternate backend) is in
# common/registration, so robot_node can use it too.
# sensornet_fusion (no DDS): quality gate, registry, triggers, joining, persisted state.
add_subdirectory(fusion)

# sensornet_fusion_server: the node's logic without DDS (options, the driver: input checks,
# what is due when), shared by the live node, the run over recordings and the tests.
add_library(sensornet_fusion_server STATIC src/fusion_driver.cpp src/fusion_server_options.cpp)
target_include_directories(sensornet_fusion_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_fusion_server PUBLIC sensornet_fusion sensornet_config
  sensornet_validation sensornet_messages PRIVATE spdlog::spdlog)
sensornet_warnings(sensornet_fusion_server)

# The binary (node/): a thin DDS shell (fusion_node) and the run over recordings.
add_executable(fusion_server node/main.cpp node/fusion_node.cpp node/recording_run.cpp)
target_link_libraries(fusion_server PRIVATE sensornet_fusion_server sensornet_dds
  sensornet_recording sensornet_io sensornet_app CLI11::CLI11)
sensornet_warnings(fusion_server)
install(TARGETS fusion_server RUNTIME DESTINATION bin)
