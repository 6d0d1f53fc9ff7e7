# MCAP format layer (tools/mcap): suites are named Mcap* (`ctest -R Mcap`).
sensornet_test(mcap_test mcap_test.cpp)
target_link_libraries(mcap_test PRIVATE sensornet_mcap)

sensornet_cli_tests(sensornet-info)
