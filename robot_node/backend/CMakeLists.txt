# sensornet_backend: the SLAM back end behind the FastSLAM front end (no DDS): submaps, a
# pose graph of scan and submap nodes, loop closure by branch-and-bound scan matching
# against finished submaps, robust sparse optimisation in the background (Hess et al.,
# "Real-time loop closure in 2D LIDAR SLAM", ICRA 2016).
add_library(sensornet_backend STATIC src/backend_options.cpp src/scan_grid.cpp src/submap.cpp
  src/submap_backend.cpp)
target_include_directories(sensornet_backend PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_backend PUBLIC sensornet_messages sensornet_pose_graph
  PRIVATE sensornet_registration sensornet_mapping sensornet_geometry)
sensornet_warnings(sensornet_backend)
