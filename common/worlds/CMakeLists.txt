# sensornet_worlds: ground-truth worlds for the simulators: a real building from a corrected
# CARMEN log mapped at its poses, and the generated rooms-loop building (no DDS, no OpenCV).
add_library(sensornet_worlds STATIC src/carmen_world.cpp src/rooms_loop_world.cpp)
target_include_directories(sensornet_worlds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_worlds PUBLIC sensornet_mapping sensornet_logs sensornet_sim)
sensornet_warnings(sensornet_worlds)
