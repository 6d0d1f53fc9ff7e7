# sensornet_io: output files written whole or not at all (atomic_file.hpp). Plain POSIX, no
# other dependency: the sensor nodes' map files go through it too.
add_library(sensornet_io STATIC src/atomic_file.cpp)
target_include_directories(sensornet_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(sensornet_io PUBLIC cxx_std_20)
sensornet_warnings(sensornet_io)
