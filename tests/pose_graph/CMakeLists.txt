# The pose graph (common/pose_graph): loop closure on a drifting square, robust losses against
# a false closure, graduated non-convexity, g2o files, the RobotGraph message, fixed nodes and determinism, input checks, background re-anchoring.
sensornet_test(pose_graph_test
  loop_closure_test.cpp robust_loss_test.cpp robust_solve_test.cpp graph_rules_test.cpp
  background_test.cpp g2o_file_test.cpp graph_message_test.cpp)
target_link_libraries(pose_graph_test PRIVATE sensornet_pose_graph)
