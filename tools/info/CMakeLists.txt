# sensornet-info: what a recording holds (topics, types, counts, span, rates), and what
# survives in a damaged one (--recover).
add_executable(sensornet-info info_main.cpp)
target_link_libraries(sensornet-info PRIVATE sensornet_mcap sensornet_app CLI11::CLI11 fmt::fmt)
sensornet_warnings(sensornet-info)
