# Scenario files: the committed scenarios (deploy/scenarios) load, validate and place their
# sensors sensibly; errors name the key or the sensor; the rooms-loop world regenerates.
sensornet_test(scenario_spec_test scenario_spec_test.cpp)
target_link_libraries(scenario_spec_test PRIVATE sensornet_scenario_spec sensornet_mapfiles)
target_compile_definitions(scenario_spec_test PRIVATE
  SENSORNET_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
