# sensornet-record-bench: what the recorder spends re-encoding each sample, against writing
# its bytes alone (the bound of a recorder handed the vendor's serialized payload). Not a
# ctest.
add_executable(sensornet-record-bench record_bench.cpp)
target_link_libraries(sensornet-record-bench PRIVATE sensornet_recording sensornet_testing
  CLI11::CLI11)
sensornet_warnings(sensornet-record-bench)
