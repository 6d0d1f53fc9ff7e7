#pragma once
// A Cyclone sertype for samples the DDS layer knows by their type name alone: the sample is
// a SerializedSample (its XCDR1 bytes with the encapsulation header), put on the wire and
// taken off it as it is. Keyless. This is what a topic needs on Cyclone without an IDL
// descriptor (the ROS 2 types of docs/ros2.md); the same shape as rmw_cyclonedds' own
// serdata, which does this for every ROS type.

#include <dds/dds.h>

#include <string_view>

namespace sensornet::dds::cyclone {

// A new sertype named `type_name`, for dds_create_topic_sertype (which takes it over).
struct ddsi_sertype* make_serialized_type(std::string_view type_name);

}  // namespace sensornet::dds::cyclone
