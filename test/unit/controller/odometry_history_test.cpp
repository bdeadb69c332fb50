// The odometry history that pairs a scan with the pose at its stamp: interpolation, the heading the short
// way round, the rules at both ends, and the ring dropping its oldest samples.

#include "firmware/controller/odometry_history.hpp"

#include <gtest/gtest.h>

namespace robogame::controller {
namespace {

core::TimePoint at_ms(std::int64_t ms) {
  return core::time_from_ns(1'000'000'000 + ms * 1'000'000);
}

TEST(OdometryHistory, InterpolatesPositionLinearlyAndHeadingTheShortWay) {
  OdometryHistory<8> h;
  ASSERT_TRUE(h.add(at_ms(0), {1.0, 2.0, 3.0}));
  ASSERT_TRUE(h.add(at_ms(20), {1.4, 1.0, -3.0}));  // heading crossed +-pi: 0.28 rad, not 6 rad
  const PoseAt mid = h.pose_at(at_ms(5), {});
  EXPECT_EQ(mid.lookup, PoseLookup::kInterpolated);
  EXPECT_NEAR(mid.pose.position.x, 1.1, 1e-12);
  EXPECT_NEAR(mid.pose.position.y, 1.75, 1e-12);
  const double turned = 0.25 * (2.0 * core::kPi - 6.0);
  EXPECT_NEAR(core::angle_difference(mid.pose.heading, 3.0), turned, 1e-12);
  // Exactly on a sample: that sample.
  const PoseAt first = h.pose_at(at_ms(0), {});
  EXPECT_EQ(first.lookup, PoseLookup::kInterpolated);
  EXPECT_EQ(first.pose.position, (core::Vec2{1.0, 2.0}));
}

TEST(OdometryHistory, FindsTheRightPairAmongManySamples) {
  OdometryHistory<16> h;
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(h.add(at_ms(20 * i), {0.1 * i, -0.05 * i, 0.02 * i}));
  }
  const PoseAt p = h.pose_at(at_ms(70), {});  // 60 to 80 ms: samples 3 and 4
  EXPECT_EQ(p.lookup, PoseLookup::kInterpolated);
  EXPECT_NEAR(p.pose.position.x, 0.35, 1e-12);
  EXPECT_NEAR(p.pose.position.y, -0.175, 1e-12);
  EXPECT_NEAR(p.pose.heading, 0.07, 1e-12);
}

TEST(OdometryHistory, HoldsTheEndsAndFallsBackWhenEmpty) {
  OdometryHistory<8> h;
  const core::Pose2 fallback{9.0, 9.0, 1.0};
  const PoseAt none = h.pose_at(at_ms(0), fallback);
  EXPECT_EQ(none.lookup, PoseLookup::kEmpty);
  EXPECT_EQ(none.pose.position, fallback.position);

  ASSERT_TRUE(h.add(at_ms(100), {1.0, 0.0, 0.5}));
  const PoseAt only = h.pose_at(at_ms(30), fallback);  // the history is shorter than the scan's lag
  EXPECT_EQ(only.lookup, PoseLookup::kOldest);
  EXPECT_EQ(only.pose.position, (core::Vec2{1.0, 0.0}));

  ASSERT_TRUE(h.add(at_ms(120), {2.0, 0.0, 0.7}));
  const PoseAt newer = h.pose_at(at_ms(150), fallback);  // held, not extrapolated
  EXPECT_EQ(newer.lookup, PoseLookup::kNewest);
  EXPECT_EQ(newer.pose.position, (core::Vec2{2.0, 0.0}));
  EXPECT_DOUBLE_EQ(newer.pose.heading, 0.7);
  const PoseAt older = h.pose_at(at_ms(99), fallback);
  EXPECT_EQ(older.lookup, PoseLookup::kOldest);
  EXPECT_EQ(older.pose.position, (core::Vec2{1.0, 0.0}));
}

TEST(OdometryHistory, RefusesStampsThatDoNotAdvance) {
  OdometryHistory<8> h;
  ASSERT_TRUE(h.add(at_ms(40), {1.0, 0.0, 0.0}));
  EXPECT_FALSE(h.add(at_ms(40), {5.0, 0.0, 0.0}));  // the same drive sample on a second tick
  EXPECT_FALSE(h.add(at_ms(20), {5.0, 0.0, 0.0}));
  EXPECT_EQ(h.size(), 1U);
  EXPECT_EQ(h.pose_at(at_ms(40), {}).pose.position, (core::Vec2{1.0, 0.0}));
}

TEST(OdometryHistory, AFullRingDropsItsOldestSamples) {
  OdometryHistory<4> h;
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(h.add(at_ms(20 * i), {static_cast<double>(i), 0.0, 0.0}));
  }
  EXPECT_EQ(h.size(), 4U);
  EXPECT_EQ(h.oldest_stamp(), at_ms(120));
  EXPECT_EQ(h.newest_stamp(), at_ms(180));
  const PoseAt gone = h.pose_at(at_ms(100), {});
  EXPECT_EQ(gone.lookup, PoseLookup::kOldest);
  EXPECT_DOUBLE_EQ(gone.pose.position.x, 6.0);
  const PoseAt kept = h.pose_at(at_ms(150), {});
  EXPECT_EQ(kept.lookup, PoseLookup::kInterpolated);
  EXPECT_NEAR(kept.pose.position.x, 7.5, 1e-12);
}

}  // namespace
}  // namespace robogame::controller
