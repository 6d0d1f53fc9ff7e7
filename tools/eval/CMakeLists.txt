# Trajectory evaluation (ATE after rigid 2D alignment, RPE of Kümmerle et al. 2009, and
# their benchmark's metric over its relations files).
# The library has no DDS; the binary is a thin CLI over it.
find_package(nlohmann_json REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)  # the relations plot

add_library(sensornet_eval STATIC
  src/trajectory.cpp
  src/association.cpp
  src/metrics.cpp
  src/evaluate.cpp
  src/relations.cpp
  src/relations_plot.cpp)
target_include_directories(sensornet_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(sensornet_eval PUBLIC cxx_std_20)
target_link_libraries(sensornet_eval PUBLIC nlohmann_json::nlohmann_json
  PRIVATE sensornet_messages sensornet_io fmt::fmt opencv_core opencv_imgproc opencv_imgcodecs)
# (messages: Pose2D for sensornet/geometry)
sensornet_warnings(sensornet_eval)

add_executable(sensornet-eval eval_main.cpp)
target_link_libraries(sensornet-eval PRIVATE sensornet_eval sensornet_io sensornet_app CLI11::CLI11)
sensornet_warnings(sensornet-eval)
