# sensornet_messages: the application-side topic types and their wire codec (no DDS).
add_library(sensornet_messages STATIC src/messages.cpp src/cdr.cpp)
target_include_directories(sensornet_messages PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/generated)
target_compile_features(sensornet_messages PUBLIC cxx_std_20)
target_link_libraries(sensornet_messages PUBLIC sensornet_geometry)
sensornet_warnings(sensornet_messages)
