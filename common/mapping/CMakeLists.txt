# sensornet_mapping: occupancy grid mapping core (grid geometry, log-odds grid, exact ray
# traversal, inverse sensor model). Plain C++ on the message structs only: no DDS, no
# OpenCV, so it runs on the Raspberry Pi sensor nodes.
add_library(sensornet_mapping STATIC
  src/grid_geometry.cpp
  src/log_odds_grid.cpp
  src/ray_traversal.cpp
  src/inverse_sensor_model.cpp)
target_include_directories(sensornet_mapping PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_mapping PUBLIC sensornet_messages)
sensornet_warnings(sensornet_mapping)

# sensornet_mapio: map files (ROS map_server PGM/PNG + YAML) and PNG rendering. Kept apart
# because it pulls in OpenCV and yaml-cpp, which the sensor nodes do not need.
if(NOT SENSORNET_SENSOR_ONLY)  # sensor_node never links it
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
  add_library(sensornet_mapio STATIC
    src/map_io.cpp
    src/map_render.cpp)
  target_link_libraries(sensornet_mapio
    PUBLIC sensornet_mapping sensornet_messages
    PRIVATE yaml-cpp opencv_core opencv_imgproc opencv_imgcodecs)
  target_compile_definitions(sensornet_mapio PRIVATE SENSORNET_MAPIO_OPENCV)
  sensornet_warnings(sensornet_mapio)
endif()

# sensornet_mapfiles: the same map_server files, PGM only, without OpenCV (sensor nodes).
add_library(sensornet_mapfiles STATIC src/map_io.cpp)
target_link_libraries(sensornet_mapfiles PUBLIC sensornet_mapping sensornet_messages PRIVATE yaml-cpp)
sensornet_warnings(sensornet_mapfiles)
