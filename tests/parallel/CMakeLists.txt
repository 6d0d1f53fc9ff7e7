# The thread pool (common/parallel) shared by SLAM and the global search.
sensornet_test(thread_pool_test thread_pool_test.cpp)
target_link_libraries(thread_pool_test PRIVATE sensornet_parallel)
