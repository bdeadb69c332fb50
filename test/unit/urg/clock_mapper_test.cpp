#include "hal/urg/clock_mapper.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace robogame::hal::urg {
namespace {

TEST(ClockMapper, FindsOffsetAndDriftUnderRandomLatency) {
  ClockMapper m;
  std::mt19937 rng(11);
  std::exponential_distribution<double> latency_ms(1.0 / 3.0);  // mean 3 ms, always >= 0
  const double drift = 80e-6;                                   // host clock runs 80 ppm fast
  const std::int64_t offset_ns = 123'456'789'000;
  double worst_ms = 0.0;
  for (int i = 0; i < 600; ++i) {  // 60 s at 10 Hz
    const std::int64_t sensor_ms = 5000 + 100 * i;
    const double true_host_ns =
        static_cast<double>(offset_ns) + static_cast<double>(sensor_ms) * 1e6 * (1.0 + drift);
    const double arrival = true_host_ns + latency_ms(rng) * 1e6;
    m.add(sensor_ms, core::time_from_ns(static_cast<std::int64_t>(arrival)));
    if (i > 300) {
      const double err_ms =
          std::abs(static_cast<double>(core::to_ns(m.to_host(sensor_ms))) - true_host_ns) / 1e6;
      worst_ms = std::max(worst_ms, err_ms);
    }
  }
  EXPECT_NEAR(m.drift(), drift, 10e-6);
  EXPECT_LT(worst_ms, 2.0);  // without the minimum filter the error would be about the mean latency
}

TEST(ClockMapper, ResetForgetsTheOldClock) {
  ClockMapper m;
  m.add(1000, core::time_from_ns(2'000'000'000));
  EXPECT_EQ(core::to_ns(m.to_host(1000)), 2'000'000'000);
  EXPECT_EQ(core::to_ns(m.to_host(1100)), 2'100'000'000);
  m.reset();
  EXPECT_EQ(m.samples(), 0U);
  m.add(0, core::time_from_ns(5'000'000'000));
  EXPECT_EQ(core::to_ns(m.to_host(0)), 5'000'000'000);
}

TEST(ClockMapper, FollowsTheLowestDelayBeforeTheFirstFit) {
  ClockMapper m;
  m.add(0, core::time_from_ns(1'010'000'000));    // 10 ms late
  m.add(100, core::time_from_ns(1'101'000'000));  // 1 ms late
  EXPECT_EQ(core::to_ns(m.to_host(200)), 1'201'000'000);
}

}  // namespace
}  // namespace robogame::hal::urg
