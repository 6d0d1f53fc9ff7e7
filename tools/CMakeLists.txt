# Tools: binaries over the libraries of common/ and the nodes, and the harness the tests and
# benchmarks share. Nothing in common/ or in a node's folder links a target defined here.
add_subdirectory(testing)

# Smoke demo: a publisher and a subscriber, one on each vendor.
foreach(name demo_publisher demo_subscriber)
  string(REPLACE "_" "-" binary "sensornet-${name}")
  add_executable(${binary} demo/${name}.cpp)
  target_link_libraries(${binary} PRIVATE sensornet_dds sensornet_app CLI11::CLI11)
  sensornet_warnings(${binary})
endforeach()

add_subdirectory(sim_robot)
add_subdirectory(eval)
add_subdirectory(scenario)
add_subdirectory(record)
add_subdirectory(info)
add_subdirectory(viz)
add_subdirectory(bridge)
add_subdirectory(ros2)
add_subdirectory(pki)

find_package(ZLIB REQUIRED)
add_executable(sensornet-world world/world_main.cpp world/corrected_log.cpp)
target_link_libraries(sensornet-world PRIVATE sensornet_worlds sensornet_mapio sensornet_app
  sensornet_eval sensornet_robot_node sensornet_logs sensornet_geometry sensornet_io ZLIB::ZLIB
  fmt::fmt spdlog::spdlog CLI11::CLI11)
sensornet_warnings(sensornet-world)
