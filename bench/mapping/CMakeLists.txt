# mapping_update_bench: scan insertion cost against the device's 100 ms scan period, with
# a naive float step-sampling insert as the baseline in the same run. Not a ctest.
find_package(benchmark REQUIRED)
add_executable(mapping_update_bench mapping_update_bench.cpp)
target_link_libraries(mapping_update_bench PRIVATE sensornet_mapping benchmark::benchmark)
sensornet_warnings(mapping_update_bench)
