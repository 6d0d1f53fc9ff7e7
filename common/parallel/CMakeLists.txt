# sensornet_parallel: a fixed pool of worker threads running an index loop (no DDS).
# robot_node's SLAM runs its particle updates on it, the fusion server's global search its
# heading partitions.
add_library(sensornet_parallel STATIC src/thread_pool.cpp)
target_include_directories(sensornet_parallel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_parallel PUBLIC Threads::Threads)
sensornet_warnings(sensornet_parallel)
