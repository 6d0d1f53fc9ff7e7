sensornet_test(global_search_test global_search_test.cpp)
target_link_libraries(global_search_test PRIVATE sensornet_global_search sensornet_sensor_core
                      sensornet_sim sensornet_worlds sensornet_logs)
target_compile_definitions(global_search_test PRIVATE SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}")
