#pragma once
// CPU and CUDA as a test parameter: SEKIRYU_DEVICE_TEST_SUITE(Suite) declares the fixture Suite and
// instantiates its TEST_P tests as Suite.Name/cpu and Suite.Name/cuda; the CUDA instance skips,
// saying so, where no CUDA device is visible (a CPU-only build, or CI without a GPU).
#include <gtest/gtest.h>

#include <ostream>
#include <string>

#include "sekiryu/sim/engine.h"

namespace sekiryu {
inline void PrintTo(Device d, std::ostream* os) { *os << device_name(d); }  // gtest's name for the parameter
}  // namespace sekiryu

namespace sekiryu::test {

class DeviceTest : public ::testing::TestWithParam<Device> {
 protected:
  void SetUp() override {
    if (GetParam() == Device::cuda && !cuda_available())
      GTEST_SKIP() << "no CUDA device visible: the CUDA instance is not run";
  }
  Device device() const { return GetParam(); }
};

inline std::string device_param_name(const ::testing::TestParamInfo<Device>& info) { return device_name(info.param); }

}  // namespace sekiryu::test

#define SEKIRYU_DEVICE_TEST_SUITE(suite)                                                                  \
  class suite : public ::sekiryu::test::DeviceTest {};                                                    \
  INSTANTIATE_TEST_SUITE_P(, suite, ::testing::Values(::sekiryu::Device::cpu, ::sekiryu::Device::cuda), \
                           ::sekiryu::test::device_param_name)
