#pragma once
// Names parameterised tests after the vendor they run on: Vendors/X.Y/fastdds.

#include <gtest/gtest.h>

#include <string>

#include "sensornet/dds/vendor.hpp"

namespace sensornet::testing {

inline std::string vendor_name(const ::testing::TestParamInfo<dds::Vendor>& param) {
  return std::string(dds::to_string(param.param));
}

inline auto all_vendors() {
  return ::testing::Values(dds::Vendor::kFastDds, dds::Vendor::kCycloneDds);
}

}  // namespace sensornet::testing
