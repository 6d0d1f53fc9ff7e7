# scip_emulator: a URG-04LX-UG01 speaking SCIP 2.0 on a pty (reusable by other tests).
add_library(scip_emulator STATIC scip_emulator.cpp)
target_include_directories(scip_emulator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scip_emulator PUBLIC sensornet_lidar Threads::Threads)
sensornet_warnings(scip_emulator)

sensornet_test(lidar_scip_codec_test scip_codec_test.cpp)
target_link_libraries(lidar_scip_codec_test PRIVATE sensornet_lidar)

sensornet_test(lidar_hokuyo_test hokuyo_scip_test.cpp)
target_link_libraries(lidar_hokuyo_test PRIVATE sensornet_lidar scip_emulator)
