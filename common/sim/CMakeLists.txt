# sensornet_sim: ground-truth worlds, exact ray casting, simulated lidars. No DDS.
add_library(sensornet_sim STATIC
  src/walker.cpp
  src/world.cpp
  src/device_model.cpp
  src/simulated_lidar.cpp
  src/simulated_lidar_source.cpp)
# lidar_source.hpp is header-only; its folder is used directly (no driver dependency).
target_include_directories(sensornet_sim PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/common/lidar/include)
target_link_libraries(sensornet_sim PUBLIC sensornet_messages Threads::Threads)
sensornet_warnings(sensornet_sim)
