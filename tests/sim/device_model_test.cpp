#include "sensornet/sim/device_model.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>

namespace sensornet::sim {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(SimDeviceModel, Urg04lxPreset) {
  const DeviceModel m = DeviceModel::urg_04lx_ug01();
  EXPECT_NO_THROW(m.validate());
  EXPECT_EQ(m.name, "URG-04LX-UG01");
  EXPECT_EQ(m.beams, 683U);
  EXPECT_FLOAT_EQ(m.angle_increment, static_cast<float>(2 * kPi / 1024));
  EXPECT_FLOAT_EQ(m.angle_min, static_cast<float>(-341 * 2 * kPi / 1024));
  EXPECT_NEAR(m.angle_of(341), 0.0, 1e-6);  // beam 341 looks straight ahead
  EXPECT_NEAR(m.angle_of(682), 341 * 2 * kPi / 1024, 1e-6);
  EXPECT_NEAR(m.angle_of(682) - m.angle_of(0), 240.0 * kPi / 180, 0.5 * kPi / 180);
  EXPECT_FLOAT_EQ(m.range_min, 0.02F);
  EXPECT_FLOAT_EQ(m.range_max, 5.6F);
  EXPECT_FLOAT_EQ(m.scan_time, 0.1F);
  EXPECT_DOUBLE_EQ(m.sigma_at(0.5), 0.010);
  EXPECT_DOUBLE_EQ(m.sigma_at(2.0), 0.020);
  EXPECT_DOUBLE_EQ(m.sigma_at(5.0), 0.050);
}

TEST(SimDeviceModel, Utm30lxPreset) {
  const DeviceModel m = DeviceModel::utm_30lx();
  EXPECT_NO_THROW(m.validate());
  EXPECT_EQ(m.beams, 1081U);
  EXPECT_FLOAT_EQ(m.angle_increment, static_cast<float>(0.25 * kPi / 180));
  EXPECT_NEAR(m.angle_of(0), -135.0 * kPi / 180, 1e-6);
  EXPECT_NEAR(m.angle_of(540), 0.0, 1e-6);
  EXPECT_NEAR(m.angle_of(1080), 135.0 * kPi / 180, 1e-5);
  EXPECT_FLOAT_EQ(m.range_min, 0.1F);
  EXPECT_FLOAT_EQ(m.range_max, 30.0F);
  EXPECT_FLOAT_EQ(m.scan_time, 0.025F);
  EXPECT_DOUBLE_EQ(m.sigma_at(9.9), 0.010);
  EXPECT_DOUBLE_EQ(m.sigma_at(10.0), 0.030);
}

void expect_rejected(DeviceModel m, const std::string& field) {
  try {
    DeviceModel::custom(m);
    FAIL() << "accepted bad " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("DeviceModel." + field), std::string::npos) << e.what();
  }
}

TEST(SimDeviceModel, CustomIsValidated) {
  DeviceModel ok;
  ok.name = "mine";
  ok.beams = 10;
  ok.angle_min = -1.0F;
  ok.angle_increment = 0.2F;
  ok.range_min = 0.05F;
  ok.range_max = 8.0F;
  ok.scan_time = 0.05F;
  EXPECT_EQ(DeviceModel::custom(ok).beams, 10U);

  DeviceModel m = ok;
  m.beams = 0;
  expect_rejected(m, "beams");
  m = ok;
  m.angle_increment = 0.0F;
  expect_rejected(m, "angle_increment");
  m = ok;
  m.range_max = 0.01F;
  expect_rejected(m, "range_max");
  m = ok;
  m.range_min = -1.0F;
  expect_rejected(m, "range_min");
  m = ok;
  m.scan_time = 0.0F;
  expect_rejected(m, "scan_time");
  m = ok;
  m.noise_sigma_near = -0.1;
  expect_rejected(m, "noise_sigma_near");
  m = ok;
  m.name.clear();
  expect_rejected(m, "name");
}

}  // namespace
}  // namespace sensornet::sim
