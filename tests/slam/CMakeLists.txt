set(SENSORNET_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data")

sensornet_test(slam_test scan_matcher_test.cpp cow_and_resampling_test.cpp)
sensornet_test(fastslam_test fastslam_test.cpp scan_preprocess_test.cpp sensor_evidence_test.cpp)
target_link_libraries(fastslam_test PRIVATE sensornet_slam sensornet_sensor_core sensornet_sim_robot sensornet_worlds sensornet_eval sensornet_logs)
target_compile_definitions(fastslam_test PRIVATE SENSORNET_SHARED_DATA="${SENSORNET_SHARED_DATA}")
target_link_libraries(slam_test PRIVATE sensornet_slam sensornet_sim sensornet_worlds)
target_compile_definitions(slam_test PRIVATE SENSORNET_SHARED_DATA="${SENSORNET_SHARED_DATA}")
