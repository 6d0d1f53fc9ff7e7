# Recording and replay over DDS in MCAP (docs/mcap.md).
#  - sensornet_recording: the layout (schemas, QoS metadata, topic filters) and a decoding
#    reader of recordings. No DDS: offline runs of fusion_server and robot_node use it.

# The IDL texts, for the schemas recordings carry; re-read when an IDL file changes.
set(_idl_header ${PROJECT_BINARY_DIR}/generated/sensornet/record/idl_texts.hpp)
set(_idl_body "#pragma once\n// Generated from idl/*.idl at configure time. Do not edit.\n#include <string_view>\nnamespace sensornet::record::idl {\n")
foreach(path ${SENSORNET_IDL_PATHS})
  get_filename_component(name ${path} NAME_WE)
  file(READ ${path} text)
  string(APPEND _idl_body "inline constexpr std::string_view k${name} = R\"sensornet_idl(${text})sensornet_idl\";\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${path})
endforeach()
string(APPEND _idl_body "}  // namespace sensornet::record::idl\n")
file(GENERATE OUTPUT ${_idl_header} CONTENT "${_idl_body}")

add_library(sensornet_recording STATIC src/recording_format.cpp src/recording_reader.cpp
  src/recording_writer.cpp src/topic_types.cpp)
target_include_directories(sensornet_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(sensornet_recording PUBLIC sensornet_messages sensornet_dds_tables
  sensornet_mcap)
sensornet_warnings(sensornet_recording)

# The DDS side: recorder and replayer (their mains are thin; tests drive them in-process).
add_library(sensornet_record_dds STATIC recorder.cpp replayer.cpp)
target_include_directories(sensornet_record_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sensornet_record_dds PUBLIC sensornet_recording sensornet_dds spdlog::spdlog)
sensornet_warnings(sensornet_record_dds)

add_executable(sensornet-record record_main.cpp)
target_link_libraries(sensornet-record PRIVATE sensornet_record_dds sensornet_app CLI11::CLI11)
sensornet_warnings(sensornet-record)

add_executable(sensornet-replay replay_main.cpp)
target_link_libraries(sensornet-replay PRIVATE sensornet_record_dds sensornet_app CLI11::CLI11)
sensornet_warnings(sensornet-replay)
