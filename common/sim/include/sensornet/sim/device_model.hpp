#pragma once
// Lidar device models: geometry, range limits, timing and range noise.
//
// Noise: range reading = true distance + N(0, sigma(r)), with
//   sigma(r) = noise_sigma_near                                   for r < noise_knee
//            = noise_sigma_far + noise_sigma_far_fraction * r     for r >= noise_knee
// then rounded to range_resolution (0 = no rounding) and clamped to [range_min,
// range_max].
// URG-04LX-UG01: the data sheet gives +-30 mm below 1 m and +-3 % of the range beyond; we
// read those as 3-sigma bounds: sigma = 10 mm below 1 m, 1 % of the range beyond.
// UTM-30LX: +-30 mm up to 10 m, +-50 mm beyond on the data sheet; modelled as sigma =
// 10 mm up to 10 m and 30 mm beyond.
// Both report whole millimetres (range_resolution = 0.001).

#include <cstdint>
#include <string>

namespace sensornet::sim {

struct DeviceModel {
  std::string name = "custom";
  uint32_t beams = 0;                     // > 0
  float angle_min = 0.0F;                 // rad, beam 0 (counter-clockwise positive, 0 = front)
  float angle_increment = 0.0F;           // rad, > 0
  float range_min = 0.0F;                 // m, >= 0
  float range_max = 0.0F;                 // m, > range_min
  float scan_time = 0.0F;                 // s per scan, > 0
  float time_increment = 0.0F;            // s between beams, >= 0 (reported in LaserScan)
  double noise_knee = 1.0;                // m
  double noise_sigma_near = 0.0;          // m, >= 0
  double noise_sigma_far = 0.0;           // m, >= 0
  double noise_sigma_far_fraction = 0.0;  // of the range, >= 0
  double range_resolution = 0.0;          // m, >= 0

  // Hokuyo URG-04LX-UG01: 683 beams over 240 deg (steps 44..725 of 1024 per turn, front
  // 384): angle_increment = 2 pi/1024, angle_min = -341 * 2 pi/1024; 0.02-5.6 m; 0.1 s.
  static DeviceModel urg_04lx_ug01();
  // Hokuyo UTM-30LX: 1081 beams at 0.25 deg over 270 deg; 0.1-30 m; 25 ms.
  static DeviceModel utm_30lx();
  // All fields given; validated (throws std::invalid_argument).
  static DeviceModel custom(DeviceModel fields);

  // Throws std::invalid_argument naming the first bad field.
  void validate() const;
  double sigma_at(double range) const;
  double angle_of(uint32_t beam) const;
};

}  // namespace sensornet::sim
