# sensornet_scenario_spec: a scenario file (world, robot, sensors, run knobs), read and checked,
# and the world it names (map_server worlds in any format OpenCV reads).
add_library(sensornet_scenario_spec STATIC src/scenario_spec.cpp src/sensor_placement.cpp)
target_include_directories(sensornet_scenario_spec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_scenario_spec
  PUBLIC sensornet_worlds sensornet_config sensornet_sim sensornet_robot_sim
  PRIVATE sensornet_mapio yaml-cpp fmt::fmt)
sensornet_warnings(sensornet_scenario_spec)

# sensornet_scenario: the runner (the robot with FastSLAM, sensors with their mappers,
# fusion's core) with its optional recording of what the robot and sensors would publish,
# and the sensornet-scenario binary.
find_package(nlohmann_json REQUIRED)
add_library(sensornet_scenario STATIC src/scenario_runner.cpp src/scenario_recorder.cpp)
target_include_directories(sensornet_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_scenario
  PUBLIC sensornet_scenario_spec sensornet_fusion
  PRIVATE sensornet_slam sensornet_robot_node sensornet_sensor_node sensornet_eval sensornet_mapio sensornet_recording sensornet_io
          nlohmann_json::nlohmann_json)
sensornet_warnings(sensornet_scenario)

add_executable(sensornet-scenario scenario_main.cpp)
target_link_libraries(sensornet-scenario PRIVATE sensornet_scenario sensornet_config sensornet_app sensornet_io CLI11::CLI11)
sensornet_warnings(sensornet-scenario)
install(TARGETS sensornet-scenario RUNTIME DESTINATION bin)
