# Registration (no DDS): global search, then ICP refinement.
add_subdirectory(registration/icp)
add_subdirectory(registration/global)
# PCL's ICP / GICP as an alternate backend (only when PCL is installed).
add_subdirectory(registration/pcl)
# The core (no DDS): quality gate, registry, triggers, joining, persisted state.
add_subdirectory(core)

# The binary: a thin DDS shell (fusion_node) and the run over recordings (recording_run),
# both over the driver (input checks, what is due when) and the core.
add_executable(fusion_server main.cpp fusion_node.cpp fusion_driver.cpp fusion_server_options.cpp
  recording_run.cpp)
target_link_libraries(fusion_server PRIVATE sensornet_fusion sensornet_config sensornet_dds
  sensornet_recording sensornet_app CLI11::CLI11)
sensornet_warnings(fusion_server)
install(TARGETS fusion_server RUNTIME DESTINATION bin)
