#include <gtest/gtest.h>

#include "firmware/core/switch_monitor.hpp"

namespace robogame::core {
namespace {

using std::chrono::milliseconds;

core::TimePoint at_ms(std::int64_t ms) {
  return core::time_from_ns(ms * 1'000'000);
}

TEST(SwitchMonitor, TheLevelReadAtStartCountsAtOnce) {
  SwitchMonitor d{SwitchMonitorParams{}};
  d.start(at_ms(0), true);
  EXPECT_TRUE(d.level());
  EXPECT_FALSE(d.update(at_ms(5), true));
  EXPECT_TRUE(d.level());
}

// One judge per fact: the hal reports the level as read, bounce and all; the game's cup_settle_s alone
// decides when a new level counts (GameTest covers the settle).
TEST(SwitchMonitor, TheLevelIsTheLineAsReadWithNoSettleTime) {
  SwitchMonitor d{SwitchMonitorParams{}};
  d.start(at_ms(0), false);
  d.edge(at_ms(100));
  EXPECT_TRUE(d.update(at_ms(101), true));  // at once, not 20 ms later
  EXPECT_TRUE(d.level());
  EXPECT_EQ(d.changed_at(), at_ms(100));  // the edge's own time
  d.edge(at_ms(102));                     // a bounce shows too
  EXPECT_TRUE(d.update(at_ms(103), false));
  EXPECT_FALSE(d.level());
  EXPECT_FALSE(d.update(at_ms(104), false));
  EXPECT_EQ(d.missed_edges(), 0U);
}

TEST(SwitchMonitor, ALevelChangeWithoutAnEdgeIsCounted) {
  SwitchMonitor d{SwitchMonitorParams{}};
  d.start(at_ms(0), false);
  EXPECT_TRUE(d.update(at_ms(10), true));  // the event was lost: the re-read level shows it
  EXPECT_EQ(d.changed_at(), at_ms(10));
  EXPECT_EQ(d.missed_edges(), 1U);
}

TEST(SwitchMonitor, FlappingIsDetectedAndClearsWhenQuiet) {
  SwitchMonitorParams p;
  p.flap_bursts = 6;
  p.flap_window = std::chrono::seconds(1);
  SwitchMonitor d{p};
  d.start(at_ms(0), false);
  bool line = false;
  for (int i = 0; i < 5; ++i) {  // 5 separate changes in 500 ms: busy play, not yet flapping
    d.edge(at_ms(100 + 100 * i));
    line = !line;
    d.update(at_ms(100 + 100 * i), line);
  }
  EXPECT_FALSE(d.flapping());
  d.edge(at_ms(660));
  line = !line;
  d.update(at_ms(660), line);
  EXPECT_TRUE(d.flapping());
  d.update(at_ms(1500), line);
  EXPECT_TRUE(d.flapping());  // edges of the last second still in the window
  d.update(at_ms(1700), line);
  EXPECT_FALSE(d.flapping());
}

TEST(SwitchMonitor, BouncyHandOversAreNotFlapping) {
  SwitchMonitor d{SwitchMonitorParams{}};
  d.start(at_ms(0), false);
  // Two hand-overs in one second, each bouncing with 7 edges within 6 ms.
  for (std::int64_t start : {100, 600}) {
    for (std::int64_t e = 0; e < 7; ++e) {
      d.edge(at_ms(start + e));
    }
  }
  d.update(at_ms(700), false);
  EXPECT_EQ(d.recent_bursts(), 2U);
  EXPECT_EQ(d.recent_edges(), 14U);
  EXPECT_FALSE(d.flapping());
}

TEST(SwitchMonitor, ChatterThatNeverSettlesIsFlapping) {
  SwitchMonitorParams p;
  p.flap_edges = 48;
  SwitchMonitor d{p};
  d.start(at_ms(0), false);
  for (std::int64_t t = 0; t < 50; ++t) {  // an edge every 5 ms: one endless burst
    d.edge(at_ms(100 + 5 * t));
  }
  d.update(at_ms(350), false);
  EXPECT_EQ(d.recent_bursts(), 1U);
  EXPECT_TRUE(d.flapping());
}

TEST(SwitchMonitor, StuckActiveIsReported) {
  SwitchMonitorParams p;
  p.stuck_active_after = std::chrono::seconds(10);
  SwitchMonitor d{p};
  d.start(at_ms(0), false);
  d.edge(at_ms(100));
  d.update(at_ms(200), true);
  ASSERT_TRUE(d.level());
  EXPECT_FALSE(d.stuck(at_ms(10'000)));
  EXPECT_TRUE(d.stuck(at_ms(10'101)));
  p.stuck_active_after = core::Duration::zero();
  SwitchMonitor off{p};
  off.start(at_ms(0), true);
  EXPECT_FALSE(off.stuck(at_ms(1'000'000)));
}

}  // namespace
}  // namespace robogame::core
