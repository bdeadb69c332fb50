#include <gtest/gtest.h>

#include "app/robogame/tick_stats.hpp"

namespace robogame::app {
namespace {

using std::chrono::microseconds;

TEST(TickStats, QuantilesFromHistogram) {
  TickStats s;
  s.period = microseconds(20'000);
  for (int i = 0; i < 99; ++i) {
    s.record(microseconds(3), microseconds(0), 0);  // bucket [2, 4) us
  }
  s.record(microseconds(900), microseconds(50), 0);  // bucket [512, 1024) us
  EXPECT_EQ(s.ticks(), 100U);
  EXPECT_EQ(s.work_quantile(0.5), microseconds(4));
  EXPECT_EQ(s.work_quantile(0.999), microseconds(1024));
  EXPECT_EQ(s.max_work(), microseconds(900));
  EXPECT_EQ(s.max_lateness(), microseconds(50));
  EXPECT_EQ(s.overruns(), 0U);
}

TEST(TickStats, OverrunsCountLongWorkAndMissedDeadlines) {
  TickStats s;
  s.period = microseconds(1'000);
  s.record(microseconds(1'500), microseconds(0), 0);
  s.record(microseconds(10), microseconds(0), 2);
  s.record(microseconds(10), microseconds(0), 0);
  EXPECT_EQ(s.overruns(), 2U);
  EXPECT_EQ(s.missed_deadlines(), 2U);
}

}  // namespace
}  // namespace robogame::app
