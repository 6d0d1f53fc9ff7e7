# sensornet_icp: 2D point-to-line / point-to-point ICP refinement (no DDS).
find_package(Eigen3 REQUIRED)

add_library(sensornet_icp STATIC
  src/point_grid_index.cpp
  src/icp.cpp)
target_include_directories(sensornet_icp PUBLIC include)
target_link_libraries(sensornet_icp PUBLIC sensornet_messages PRIVATE Eigen3::Eigen)
sensornet_warnings(sensornet_icp)
