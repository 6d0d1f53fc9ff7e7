# Trajectory evaluation tests. Suites are named Eval* (`ctest -R ^Eval`); the real-data
# tests read SENSORNET_DATA_DIR/carmen and SENSORNET_DATA_DIR/benchmark.
sensornet_test(eval_test
  trajectory_io_test.cpp
  association_test.cpp
  metrics_test.cpp
  real_data_test.cpp
  relations_test.cpp
  relations_plot_test.cpp)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)  # reads the plot back
target_link_libraries(eval_test PRIVATE sensornet_eval opencv_core opencv_imgcodecs)
target_compile_definitions(eval_test PRIVATE SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}")

sensornet_test(eval_cli_test cli_test.cpp)
target_link_libraries(eval_cli_test PRIVATE sensornet_eval)  # headers, nlohmann_json
target_compile_definitions(eval_cli_test PRIVATE SENSORNET_EVAL_BINARY="$<TARGET_FILE:sensornet-eval>"
  SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}")
add_dependencies(eval_cli_test sensornet-eval)

sensornet_cli_tests(sensornet-eval)
add_test(NAME sensornet-eval.traj.help COMMAND sensornet-eval traj --help)
set_tests_properties(sensornet-eval.traj.help PROPERTIES PASS_REGULAR_EXPRESSION "EST.*REF")
add_test(NAME sensornet-eval.relations.help COMMAND sensornet-eval relations --help)
set_tests_properties(sensornet-eval.relations.help PROPERTIES PASS_REGULAR_EXPRESSION "TRAJ.*RELATIONS")
