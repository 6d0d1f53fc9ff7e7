#include "sensornet/sim/device_model.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace sensornet::sim {

namespace {
constexpr double kPi = std::numbers::pi;

void check(bool ok, const char* field, const char* rule) {
  if (!ok) throw std::invalid_argument(std::string("DeviceModel.") + field + ": " + rule);
}
bool finite(double v) { return std::isfinite(v); }
}  // namespace

DeviceModel DeviceModel::urg_04lx_ug01() {
  DeviceModel m;
  m.name = "URG-04LX-UG01";
  m.beams = 683;
  const double step = 2.0 * kPi / 1024.0;
  m.angle_increment = static_cast<float>(step);
  m.angle_min = static_cast<float>(-341.0 * step);
  m.range_min = 0.02F;
  m.range_max = 5.6F;
  m.scan_time = 0.1F;
  m.time_increment = 0.1F / 1024.0F;
  m.noise_knee = 1.0;
  m.noise_sigma_near = 0.010;
  m.noise_sigma_far = 0.0;
  m.noise_sigma_far_fraction = 0.01;
  m.range_resolution = 0.001;
  return m;
}

DeviceModel DeviceModel::utm_30lx() {
  DeviceModel m;
  m.name = "UTM-30LX";
  m.beams = 1081;
  const double step = 0.25 * kPi / 180.0;
  m.angle_increment = static_cast<float>(step);
  m.angle_min = static_cast<float>(-540.0 * step);  // -135 deg
  m.range_min = 0.1F;
  m.range_max = 30.0F;
  m.scan_time = 0.025F;
  m.time_increment = 0.025F / 1440.0F;
  m.noise_knee = 10.0;
  m.noise_sigma_near = 0.010;
  m.noise_sigma_far = 0.030;
  m.noise_sigma_far_fraction = 0.0;
  m.range_resolution = 0.001;
  return m;
}

DeviceModel DeviceModel::custom(DeviceModel fields) {
  fields.validate();
  return fields;
}

void DeviceModel::validate() const {
  check(!name.empty(), "name", "must not be empty");
  check(beams > 0, "beams", "must be > 0");
  check(finite(angle_min), "angle_min", "must be finite");
  check(finite(angle_increment) && angle_increment > 0.0F, "angle_increment", "must be > 0");
  check(finite(range_min) && range_min >= 0.0F, "range_min", "must be >= 0");
  check(finite(range_max) && range_max > range_min, "range_max", "must be > range_min");
  check(finite(scan_time) && scan_time > 0.0F, "scan_time", "must be > 0");
  check(finite(time_increment) && time_increment >= 0.0F, "time_increment", "must be >= 0");
  check(finite(noise_knee) && noise_knee >= 0.0, "noise_knee", "must be >= 0");
  check(finite(noise_sigma_near) && noise_sigma_near >= 0.0, "noise_sigma_near", "must be >= 0");
  check(finite(noise_sigma_far) && noise_sigma_far >= 0.0, "noise_sigma_far", "must be >= 0");
  check(finite(noise_sigma_far_fraction) && noise_sigma_far_fraction >= 0.0,
        "noise_sigma_far_fraction", "must be >= 0");
  check(finite(range_resolution) && range_resolution >= 0.0, "range_resolution", "must be >= 0");
}

double DeviceModel::sigma_at(double range) const {
  if (range < noise_knee) return noise_sigma_near;
  return noise_sigma_far + noise_sigma_far_fraction * range;
}

double DeviceModel::angle_of(uint32_t beam) const {
  return double{angle_min} + static_cast<double>(beam) * double{angle_increment};
}

}  // namespace sensornet::sim
