# sensornet_mapping: occupancy grid mapping (grid geometry, log-odds grid, exact ray
# traversal, inverse sensor model) and map_server files (YAML + binary PGM). Plain C++ on the
# message structs: no DDS, no OpenCV, so it runs on the Raspberry Pi sensor nodes.
add_library(sensornet_mapping STATIC
  src/grid_geometry.cpp
  src/log_odds_grid.cpp
  src/ray_traversal.cpp
  src/inverse_sensor_model.cpp
  src/map_io.cpp)
target_include_directories(sensornet_mapping PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_mapping PUBLIC sensornet_messages PRIVATE sensornet_io yaml-cpp)
sensornet_warnings(sensornet_mapping)

# sensornet_mapio: OpenCV's image codecs for map files (PNG, map_png.hpp) and the rendered
# PNG of a map with the sensors drawn (map_render.hpp). Kept apart: the sensor nodes do not
# need OpenCV.
if(NOT SENSORNET_SENSOR_ONLY)  # sensor_node never links it
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
  add_library(sensornet_mapio STATIC src/map_png.cpp src/map_render.cpp)
  target_link_libraries(sensornet_mapio
    PUBLIC sensornet_mapping sensornet_messages
    PRIVATE sensornet_io opencv_core opencv_imgproc opencv_imgcodecs)
  sensornet_warnings(sensornet_mapio)
endif()
