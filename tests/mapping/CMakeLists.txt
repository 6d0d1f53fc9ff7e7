# Mapping core tests. Every suite is named Mapping* so `ctest -R ^Mapping` selects them.
sensornet_test(mapping_test
  grid_geometry_test.cpp
  ray_traversal_test.cpp
  log_odds_grid_test.cpp
  inverse_sensor_model_test.cpp
  known_pose_mapping_test.cpp)
target_link_libraries(mapping_test PRIVATE sensornet_mapping)

sensornet_test(mapio_test
  map_io_test.cpp
  map_render_test.cpp)
target_link_libraries(mapio_test PRIVATE sensornet_mapio)
