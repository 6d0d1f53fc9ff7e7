# sensornet_pose_graph: a 2D pose graph (SE(2) nodes, relative-pose edges with robust losses)
# and its sparse optimisation through Ceres (no DDS). The back end behind robot_node's
# FastSLAM front end, and the graph fusion_server puts the fixed sensors into.
find_package(Eigen3 REQUIRED)
find_package(Ceres 2.1 REQUIRED)
add_library(sensornet_pose_graph STATIC
  src/pose_graph.cpp src/optimize.cpp src/apply_result.cpp src/robust_solve.cpp
  src/g2o_file.cpp src/graph_message.cpp)
target_include_directories(sensornet_pose_graph PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_pose_graph
  PUBLIC sensornet_messages sensornet_geometry Eigen3::Eigen
  PRIVATE Ceres::ceres fmt::fmt)
sensornet_warnings(sensornet_pose_graph)
