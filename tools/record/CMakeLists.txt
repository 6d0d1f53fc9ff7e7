# sensornet_record: the recorder and the replayer over DDS (their mains are thin; tests drive them in-process).
add_library(sensornet_record STATIC src/recorder.cpp src/replayer.cpp)
target_include_directories(sensornet_record PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_record PUBLIC sensornet_recording sensornet_viz sensornet_dds
  spdlog::spdlog)
sensornet_warnings(sensornet_record)

add_executable(sensornet-record record_main.cpp)
target_link_libraries(sensornet-record PRIVATE sensornet_record sensornet_app CLI11::CLI11)
sensornet_warnings(sensornet-record)

add_executable(sensornet-replay replay_main.cpp)
target_link_libraries(sensornet-replay PRIVATE sensornet_record sensornet_app CLI11::CLI11)
sensornet_warnings(sensornet-replay)
