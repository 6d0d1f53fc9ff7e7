#pragma once
// sensornet-ros2's work: a reader of every sensornet topic, each sample republished as ROS 2
// publishes such data (docs/ros2.md): the visualisation messages of common/viz (maps, scans,
// the path, the sensors' poses, /tf and /tf_static) and the robot's odometry, each on its
// "rt/" topic under its ROS type name, in ROS 2's own bytes, keyless, with the QoS of
// ros2_topics.hpp. Writers are made as their topics first carry something.

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "sensornet/dds/participant.hpp"
#include "sensornet/viz/viz_converter.hpp"

namespace sensornet::ros2 {

struct FacadeOptions {
  std::string base_frame = "base_link";  // the robot's frame: child of /odom's messages
};

class Ros2Facade {
 public:
  // `sensornet`: where sensornet's topics are read; `ros`: where the ROS 2 topics are
  // written (the same participant, or one on the ROS 2 machines' domain).
  Ros2Facade(dds::Participant& sensornet, dds::Participant& ros, FacadeOptions options = {});
  ~Ros2Facade();

  void spin_once(std::chrono::steady_clock::duration timeout);
  uint64_t samples() const { return samples_; }      // sensornet samples read
  uint64_t published() const { return published_; }  // ROS 2 messages written
  std::vector<std::string> topics() const;           // the rt/ topics written so far
  uint64_t dropped() const;  // samples the DDS queues lost because republishing fell behind

 private:
  template <class T>
  void on_sample(const std::string& topic, const T& message);
  void publish(const std::string& topic, std::string_view ros_type, std::vector<uint8_t> bytes);

  dds::Participant& sensornet_;
  dds::Participant& ros_;
  FacadeOptions options_;
  viz::VizConverter viz_;
  std::map<std::string, dds::Writer<dds::SerializedSample>> writers_;  // by common/viz topic
  std::set<std::string> failed_;  // topics the vendor refused a writer for
  std::vector<std::unique_ptr<dds::AnyReader>> subscriptions_;
  uint64_t samples_ = 0;
  uint64_t published_ = 0;
};

}  // namespace sensornet::ros2
