#include <gtest/gtest.h>

#include "hal/gpio/debounce.hpp"

namespace robogame::hal::gpio {
namespace {

using std::chrono::milliseconds;

core::TimePoint at_ms(std::int64_t ms) {
  return core::time_from_ns(ms * 1'000'000);
}

TEST(Debouncer, TheLevelReadAtStartCountsAtOnce) {
  Debouncer d{DebounceParams{}};
  d.start(at_ms(0), true);
  EXPECT_TRUE(d.level());
  EXPECT_FALSE(d.update(at_ms(5), true));
  EXPECT_TRUE(d.level());
}

TEST(Debouncer, BounceIsFilteredAndTheNewLevelCountsOnceStable) {
  DebounceParams p;
  p.debounce = milliseconds(20);
  Debouncer d{p};
  d.start(at_ms(0), false);
  // A press at 100 ms bouncing for 6 ms: edges at 100, 101, 103, 104, 106; the contact ends closed.
  int changes = 0;
  bool line = false;
  for (std::int64_t t = 95; t <= 140; ++t) {
    for (std::int64_t e : {100, 101, 103, 104, 106}) {
      if (e == t) {
        d.edge(at_ms(t));
        line = !line;
      }
    }
    changes += d.update(at_ms(t), line) ? 1 : 0;
    if (t < 126) {
      EXPECT_FALSE(d.level()) << "at " << t << " ms: bounce leaked through";
    }
  }
  EXPECT_EQ(changes, 1);
  EXPECT_TRUE(d.level());
  EXPECT_EQ(d.changed_at(), at_ms(106));  // when it really settled
}

TEST(Debouncer, ARealPressIsSeenWithinTheDebounceTime) {
  DebounceParams p;
  p.debounce = milliseconds(20);
  Debouncer d{p};
  d.start(at_ms(0), false);
  d.edge(at_ms(50));
  EXPECT_FALSE(d.update(at_ms(69), true));  // 19 ms: not yet
  EXPECT_TRUE(d.update(at_ms(70), true));   // 20 ms stable: it counts
  EXPECT_TRUE(d.level());
}

TEST(Debouncer, AGlitchShorterThanTheDebounceTimeNeverShows) {
  Debouncer d{DebounceParams{}};
  d.start(at_ms(0), false);
  d.edge(at_ms(10));
  EXPECT_FALSE(d.update(at_ms(12), true));
  d.edge(at_ms(14));  // released again after 4 ms
  for (std::int64_t t = 15; t < 60; ++t) {
    EXPECT_FALSE(d.update(at_ms(t), false));
  }
  EXPECT_FALSE(d.level());
  EXPECT_EQ(d.glitches(), 1U);
}

TEST(Debouncer, ALevelChangeWithoutAnEdgeIsStillDebounced) {
  Debouncer d{DebounceParams{}};
  d.start(at_ms(0), false);
  EXPECT_FALSE(d.update(at_ms(10), true));  // the event was lost: the re-read level shows it
  EXPECT_FALSE(d.update(at_ms(20), true));
  EXPECT_TRUE(d.update(at_ms(30), true));
  EXPECT_EQ(d.missed_edges(), 1U);
}

TEST(Debouncer, FlappingIsDetectedAndClearsWhenQuiet) {
  DebounceParams p;
  p.flap_bursts = 6;
  p.flap_window = std::chrono::seconds(1);
  Debouncer d{p};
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

TEST(Debouncer, BouncyHandOversAreNotFlapping) {
  Debouncer d{DebounceParams{}};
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

TEST(Debouncer, ChatterThatNeverSettlesIsFlapping) {
  DebounceParams p;
  p.flap_edges = 48;
  Debouncer d{p};
  d.start(at_ms(0), false);
  for (std::int64_t t = 0; t < 50; ++t) {  // an edge every 5 ms: one endless burst
    d.edge(at_ms(100 + 5 * t));
  }
  d.update(at_ms(350), false);
  EXPECT_EQ(d.recent_bursts(), 1U);
  EXPECT_TRUE(d.flapping());
  EXPECT_FALSE(d.level());  // and never settled
}

TEST(Debouncer, StuckActiveIsReported) {
  DebounceParams p;
  p.stuck_active_after = std::chrono::seconds(10);
  Debouncer d{p};
  d.start(at_ms(0), false);
  d.edge(at_ms(100));
  d.update(at_ms(200), true);
  ASSERT_TRUE(d.level());
  EXPECT_FALSE(d.stuck(at_ms(10'000)));
  EXPECT_TRUE(d.stuck(at_ms(10'101)));
  p.stuck_active_after = core::Duration::zero();
  Debouncer off{p};
  off.start(at_ms(0), true);
  EXPECT_FALSE(off.stuck(at_ms(1'000'000)));
}

}  // namespace
}  // namespace robogame::hal::gpio
