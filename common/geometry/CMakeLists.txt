# sensornet_geometry: SE(2) poses, composition and angle wrapping (header only).
add_library(sensornet_geometry INTERFACE)
target_include_directories(sensornet_geometry INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(sensornet_geometry INTERFACE cxx_std_20)
