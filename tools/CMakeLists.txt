# Smoke demo (issue 2): a publisher and a subscriber, one on each vendor.
foreach(name demo_publisher demo_subscriber)
  string(REPLACE "_" "-" binary "sensornet-${name}")
  add_executable(${binary} demo/${name}.cpp)
  target_link_libraries(${binary} PRIVATE sensornet_dds sensornet_app CLI11::CLI11)
  sensornet_warnings(${binary})
endforeach()

add_subdirectory(scenario)

add_executable(sensornet-world world/world_main.cpp)
target_link_libraries(sensornet-world PRIVATE sensornet_worlds sensornet_scenario_worlds sensornet_mapio
  sensornet_app CLI11::CLI11)
sensornet_warnings(sensornet-world)
add_subdirectory(eval)
add_subdirectory(mcap)
add_subdirectory(record)
