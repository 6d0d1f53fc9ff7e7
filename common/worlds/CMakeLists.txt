# sensornet_worlds: simulation worlds from real logs (mapping + logs + sim; no DDS, no OpenCV).
add_library(sensornet_worlds STATIC src/carmen_world.cpp)
target_include_directories(sensornet_worlds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_worlds PUBLIC sensornet_mapping sensornet_logs sensornet_sim)
sensornet_warnings(sensornet_worlds)
