// PersonTracker::predicted_at: a tracked person moved on to a later time by the tracker's own motion model
// (the turning constant-velocity filter) without changing the tracker; an injected estimate by the
// straight model from its own stamp.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "app/robogame-sim/world/gait.hpp"
#include "app/robogame-sim/world/laser_model.hpp"
#include "app/robogame-sim/world/scene.hpp"
#include "firmware/perception/tracker.hpp"

namespace robogame::perception {
namespace {

core::TimePoint at_s(double t) {
  return core::time_from_ns(1'000'000'000 + std::llround(t * 1e9));
}

// The one confirmed person, or nullptr.
const PersonEstimate* the_person(const PersonTracker& tracker) {
  return tracker.people().size() == 1 ? &tracker.people()[0] : nullptr;
}

// A person walking a circle of radius 1.2 m round (2.5, 0) at 0.9 m/s (0.75 rad/s), seen by a laser at
// the origin, one scan every 0.1 s; `hidden_from` on, the person is not in the scans.
class CircleWalk {
 public:
  explicit CircleWalk(PersonTracker& tracker) : tracker_(tracker), caster_(laser_params(), 5) {}

  core::Vec2 position(double t) const {
    return core::Vec2{2.5, 0.0} + core::unit_vector(kRate * t - core::kPi / 2) * kRadius;
  }

  void scan_at(double t, bool person_visible) {
    sim::Scene scene;
    scene.segments.push_back({{-2.0, -4.0}, {8.0, -4.0}});
    scene.segments.push_back({{8.0, -4.0}, {8.0, 4.0}});
    scene.segments.push_back({{8.0, 4.0}, {-2.0, 4.0}});
    if (person_visible) {
      const double heading = kRate * t;
      body_.set_state(position(t), heading, kRate * kRadius);
      body_.add_to(scene);
    }
    caster_.scan_from({}, scene.segments, scene.circles, at_s(t), scan_);
    ASSERT_EQ(tracker_.process(scan_, {}), ScanStatus::kOk);
  }

  static constexpr double kRadius = 1.2;
  static constexpr double kRate = 0.75;

 private:
  static sim::LaserParams laser_params() {
    sim::LaserParams p;
    p.sigma_near = 0.005;
    p.sigma_relative = 0.0;
    p.dropout = 0.0;
    return p;
  }

  PersonTracker& tracker_;
  sim::LaserModel caster_;
  sim::WalkingPerson body_;
  core::LaserScan scan_;
};

TEST(TrackerPrediction, FollowsTheTrackThroughItsTurnAndLeavesTheTrackerUnchanged) {
  auto tracker = std::make_unique<PersonTracker>();
  auto twin = std::make_unique<PersonTracker>();
  CircleWalk walk(*tracker);
  CircleWalk twin_walk(*twin);
  double t = 0.0;
  for (; t < 6.0; t += 0.1) {
    walk.scan_at(t, true);
    twin_walk.scan_at(t, true);
    if (the_person(*tracker) != nullptr) {
      // Asked between scans on one of the two trackers only: they must stay identical.
      (void)tracker->predicted_at(*the_person(*tracker), at_s(t + 0.05));
    }
  }
  ASSERT_NE(the_person(*tracker), nullptr);
  ASSERT_NE(the_person(*twin), nullptr);
  const PersonEstimate p = *the_person(*tracker);
  EXPECT_EQ(p.position, the_person(*twin)->position);
  EXPECT_EQ(p.velocity, the_person(*twin)->velocity);
  EXPECT_EQ(p.heading, the_person(*twin)->heading);

  // At its own time the estimate is itself.
  const PersonEstimate same = tracker->predicted_at(p, p.stamp);
  EXPECT_EQ(same.position, p.position);

  // 0.3 s ahead: the velocity has turned the way the person turns (counter-clockwise), and the position
  // is ahead along the velocity, bent towards the turn.
  const PersonEstimate ahead = tracker->predicted_at(p, p.stamp + core::from_seconds(0.3));
  const double turned = core::angle_difference(ahead.velocity.angle(), p.velocity.angle());
  EXPECT_GT(turned, 0.05);
  EXPECT_LT(turned, 0.5);
  EXPECT_NEAR(ahead.heading, ahead.velocity.angle(), 1e-12);
  const core::Vec2 straight = p.position + p.velocity * 0.3;
  EXPECT_GT(core::distance(ahead.position, straight), 0.005);
  EXPECT_GT((ahead.position - straight).dot(core::rotate(p.velocity, core::kPi / 2)), 0.0);
  EXPECT_LT(core::distance(ahead.position, walk.position(t - 0.1 + 0.3)), 0.15);
  EXPECT_GT(ahead.position_variance_xx, p.position_variance_xx);
}

// A scan that misses the person coasts the track to that scan's time while its stamp stays at the last
// scan that saw them: the prediction starts from the filter's time, not from the stamp.
TEST(TrackerPrediction, ACoastingTrackIsPredictedFromTheLatestScan) {
  auto tracker = std::make_unique<PersonTracker>();
  CircleWalk walk(*tracker);
  double t = 0.0;
  for (; t < 6.0; t += 0.1) {
    walk.scan_at(t, true);
  }
  walk.scan_at(t, false);  // hidden for one scan
  ASSERT_NE(the_person(*tracker), nullptr);
  const PersonEstimate p = *the_person(*tracker);
  EXPECT_EQ(p.missed_scans, 1U);
  EXPECT_LT(p.stamp, at_s(t));
  // At the latest scan's time the filter's state is the estimate: nothing to add.
  const PersonEstimate at_latest = tracker->predicted_at(p, at_s(t));
  EXPECT_EQ(at_latest.position, p.position);
}

TEST(TrackerPrediction, AnInjectedEstimateMovesStraightFromItsStamp) {
  const PersonTracker tracker;
  PersonEstimate p;
  p.track_id = 7;
  p.position = {2.0, 1.0};
  p.velocity = {0.4, -0.2};
  p.heading = 1.0;  // facing somewhere else than where they walk: held
  p.stamp = at_s(3.0);
  const PersonEstimate ahead = tracker.predicted_at(p, at_s(3.5));
  EXPECT_NEAR(ahead.position.x, 2.2, 1e-12);
  EXPECT_NEAR(ahead.position.y, 0.9, 1e-12);
  EXPECT_EQ(ahead.velocity, p.velocity);
  EXPECT_DOUBLE_EQ(ahead.heading, 1.0);
  EXPECT_EQ(ahead.stamp, p.stamp);  // still the time of the measurement

  const PersonEstimate back = tracker.predicted_at(p, at_s(2.0));  // earlier than its stamp: unchanged
  EXPECT_EQ(back.position, p.position);

  PersonEstimate unknown_speed = p;
  unknown_speed.velocity = {NAN, 0.0};
  EXPECT_EQ(tracker.predicted_at(unknown_speed, at_s(3.5)).position, p.position);
}

}  // namespace
}  // namespace robogame::perception
