# sensornet_recording: how DDS traffic is laid out in MCAP (schemas, QoS metadata, topic
# filters; docs/mcap.md), a writer and a decoding reader of recordings. No DDS: the offline
# runs of robot_node and fusion_server and the scenario runner use it.

# The IDL texts, for the schemas recordings carry; re-read when an IDL file changes.
set(_idl_header ${PROJECT_BINARY_DIR}/generated/sensornet/recording/idl_texts.hpp)
set(_idl_body "#pragma once\n// Generated from idl/*.idl at configure time. Do not edit.\n#include <string_view>\nnamespace sensornet::recording::idl {\n")
foreach(path ${SENSORNET_IDL_PATHS})
  get_filename_component(name ${path} NAME_WE)
  file(READ ${path} text)
  string(APPEND _idl_body "inline constexpr std::string_view k${name} = R\"sensornet_idl(${text})sensornet_idl\";\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${path})
endforeach()
string(APPEND _idl_body "}  // namespace sensornet::recording::idl\n")
file(GENERATE OUTPUT ${_idl_header} CONTENT "${_idl_body}")

add_library(sensornet_recording STATIC src/recording_format.cpp src/recording_reader.cpp
  src/recording_writer.cpp src/topic_types.cpp)
target_include_directories(sensornet_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(sensornet_recording PUBLIC sensornet_messages sensornet_dds_tables
  sensornet_mcap)
sensornet_warnings(sensornet_recording)
