// The scan matcher (ego-motion from consecutive scans) on simulated URG-04LX scans with a known motion.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "app/leg_model/leg_model_file.hpp"
#include "app/robogame-sim/world/gait.hpp"
#include "app/robogame-sim/world/laser_model.hpp"
#include "app/robogame-sim/world/scene.hpp"
#include "firmware/perception/ego_motion.hpp"
#include "firmware/perception/scan_matcher.hpp"
#include "test/support/alloc_counter.hpp"

namespace robogame::perception {
namespace {

core::TimePoint at(double t) {
  return core::time_from_ns(static_cast<std::int64_t>(1e9 + t * 1e9));
}

// A room of 7 m x 5 m with a pillar, a box and a chair: every direction is constrained.
sim::Scene room() {
  sim::Scene scene;
  scene.segments.push_back({{-3.0, -2.0}, {4.0, -2.0}});
  scene.segments.push_back({{4.0, -2.0}, {4.0, 3.0}});
  scene.segments.push_back({{4.0, 3.0}, {-3.0, 3.0}});
  scene.segments.push_back({{-3.0, 3.0}, {-3.0, -2.0}});
  scene.segments.push_back({{2.0, 1.5}, {2.8, 1.5}});  // a box
  scene.segments.push_back({{2.8, 1.5}, {2.8, 2.2}});
  scene.circles.push_back({{1.0, -1.2}, 0.15});  // a pillar
  scene.circles.push_back({{-1.5, 1.8}, 0.02});  // chair legs
  scene.circles.push_back({{-1.1, 1.8}, 0.02});
  return scene;
}

// A corridor 1.6 m wide, far longer than the laser's reach: its length is not in the scan.
sim::Scene corridor() {
  sim::Scene scene;
  scene.segments.push_back({{-30.0, -0.8}, {30.0, -0.8}});
  scene.segments.push_back({{-30.0, 0.8}, {30.0, 0.8}});
  return scene;
}

struct Caster {
  explicit Caster(double sigma = 0.01) : model(params(sigma), 7) {}
  static sim::LaserParams params(double sigma) {
    sim::LaserParams p;
    p.sigma_near = sigma;
    p.sigma_relative = 0.0;
    p.dropout = 0.01;
    return p;
  }
  const core::LaserScan& cast(const sim::Scene& scene, const core::Pose2& laser, double t) {
    model.scan_from(laser, scene.segments, scene.circles, at(t), *scan);
    return *scan;
  }
  sim::LaserModel model;
  std::unique_ptr<core::LaserScan> scan = std::make_unique<core::LaserScan>();
};

TEST(ScanMatcher, RecoversAKnownMotionInARoom) {
  const sim::Scene scene = room();
  Caster caster;
  // Forward, sideways and turning at once, as a Robotino may: 0.08 m, 0.03 m and 0.15 rad in 0.1 s.
  for (const core::Pose2 motion : {core::Pose2{0.08, 0.03, 0.15}, core::Pose2{-0.05, 0.0, -0.2},
                                   core::Pose2{0.0, 0.0, 0.0}, core::Pose2{0.15, -0.05, 0.05}}) {
    ScanMatcher matcher;
    const core::Pose2 start{0.3, 0.2, 0.4};
    EXPECT_EQ(matcher.match(caster.cast(scene, start, 0.0)).status, MatchStatus::kNoReference);
    const MotionEstimate e = matcher.match(caster.cast(scene, start.compose(motion), 0.1));
    EXPECT_EQ(e.status, MatchStatus::kMatched) << e.inliers << " " << e.rms_residual << " " << e.constraint;
    EXPECT_NEAR(e.motion.position.x, motion.position.x, 0.01);
    EXPECT_NEAR(e.motion.position.y, motion.position.y, 0.01);
    EXPECT_NEAR(e.motion.heading, motion.heading, 0.005);
    EXPECT_GT(e.inlier_share, 0.6);
    EXPECT_GT(e.constraint, 0.1);
  }
}

TEST(ScanMatcher, FollowsARobotDrivingRoundARoom) {
  // 10 s of driving on a curve at 0.5 m/s and 0.6 rad/s: the integrated pose stays within 0.1 m and 0.03 rad.
  const sim::Scene scene = room();
  Caster caster;
  EgoMotion ego;
  const core::Pose2 start{-1.0, -0.5, 0.2};
  core::Pose2 truth = start;
  for (int k = 0; k <= 100; ++k) {
    const core::Pose2 estimated = ego.advance(caster.cast(scene, truth, 0.1 * k));
    const core::Pose2 truth_relative = start.relative(truth);
    ASSERT_LT(core::distance(estimated.position, truth_relative.position), 0.1) << "scan " << k;
    ASSERT_LT(std::fabs(core::angle_difference(estimated.heading, truth_relative.heading)), 0.03) << k;
    truth = truth.compose({0.05, 0.0, 0.06});
  }
  EXPECT_EQ(ego.count(MatchStatus::kMatched), 100U);
}

TEST(ScanMatcher, ReportsACorridorsLengthAsLeftToThePrior) {
  const sim::Scene scene = corridor();
  Caster caster;
  ScanMatcher matcher;
  (void)matcher.match(caster.cast(scene, {0.0, 0.0, 0.0}, 0.0));
  // Standing still: nothing tells the corridor's length, so the prior (no motion) decides it.
  const MotionEstimate still = matcher.match(caster.cast(scene, {0.0, 0.05, 0.02}, 0.1));
  EXPECT_EQ(still.status, MatchStatus::kDegenerate)
      << still.inliers << " of " << still.points << " rms " << still.rms_residual;
  EXPECT_LT(still.constraint, ScanMatcherParams{}.min_constraint);
  // The constrained directions are still measured: across the corridor and the turn.
  EXPECT_NEAR(still.motion.position.y, 0.05, 0.01);
  EXPECT_NEAR(still.motion.heading, 0.02, 0.005);
  EXPECT_NEAR(still.motion.position.x, 0.0, 0.01);
}

TEST(ScanMatcher, RefusesAFeaturelessSceneAndGivesNoMotion) {
  sim::Scene empty;  // nothing within the laser's reach: no returns at all
  Caster caster;
  ScanMatcher matcher;
  (void)matcher.match(caster.cast(empty, {}, 0.0));
  const MotionEstimate e = matcher.match(caster.cast(empty, {}, 0.1));
  EXPECT_EQ(e.status, MatchStatus::kPredicted);
  EXPECT_EQ(e.inliers, 0);
  EXPECT_DOUBLE_EQ(e.motion.position.norm(), 0.0);
  EXPECT_DOUBLE_EQ(e.motion.heading, 0.0);
}

TEST(ScanMatcher, APoorMatchGivesTheDecayingPredictionNotAnInventedMotion) {
  // Moving at 0.5 m/s, then the room is gone (a fogged or blocked laser): the prediction, halved per scan.
  const sim::Scene scene = room();
  const sim::Scene empty;
  Caster caster;
  ScanMatcher matcher;
  core::Pose2 truth{0.0, 0.0, 0.0};
  for (int k = 0; k < 5; ++k) {
    (void)matcher.match(caster.cast(scene, truth, 0.1 * k));
    truth = truth.compose({0.05, 0.0, 0.0});
  }
  double expected = 0.05;
  for (int k = 5; k < 10; ++k) {
    const MotionEstimate e = matcher.match(caster.cast(empty, truth, 0.1 * k));
    EXPECT_EQ(e.status, MatchStatus::kPredicted);
    EXPECT_NEAR(e.motion.position.x, expected, 0.005) << k;
    expected *= 0.5;
  }
}

TEST(ScanMatcher, AWalkingPersonInFrontDoesNotBiasIt) {
  // A person (two legs) walks across 0.8-1.2 m in front of a robot that turns; their legs are left out
  // as the tracker's leg candidates would be; the walls decide the motion.
  Caster caster;
  ScanMatcher matcher;
  core::Pose2 truth{0.0, 0.0, 0.0};
  const core::Pose2 step{0.04, 0.0, 0.1};
  double worst = 0.0;
  for (int k = 0; k < 20; ++k) {
    sim::Scene scene = room();
    const core::Vec2 person{1.0, -0.6 + 0.12 * k};  // 1.2 m/s across, laser frame of the start
    scene.circles.push_back({person + core::Vec2{0.0, 0.1}, 0.06});
    scene.circles.push_back({person - core::Vec2{0.0, 0.1}, 0.06});
    const MotionEstimate e = matcher.match(caster.cast(scene, truth, 0.1 * k));
    // The person's place in this scan's laser frame, as the tracker reports it.
    const core::Vec2 seen = truth.inverse_transform(person);
    matcher.exclude(std::span<const core::Vec2>(&seen, 1));
    if (k > 0) {
      EXPECT_NE(e.status, MatchStatus::kPredicted);
      worst = std::max(worst, core::distance(e.motion.position, step.position));
      EXPECT_NEAR(e.motion.heading, step.heading, 0.005) << k;
    }
    truth = truth.compose(step);
  }
  EXPECT_LT(worst, 0.01);
}

TEST(ScanMatcher, MatchingAScanAllocatesNothing) {
  const sim::Scene scene = room();
  Caster caster;
  auto matcher = std::make_unique<ScanMatcher>();
  std::vector<std::unique_ptr<core::LaserScan>> scans;
  core::Pose2 truth;
  for (int k = 0; k < 10; ++k) {
    scans.push_back(std::make_unique<core::LaserScan>(caster.cast(scene, truth, 0.1 * k)));
    truth = truth.compose({0.05, 0.0, 0.05});
  }
  const core::Vec2 place{1.0, 0.0};
  const std::size_t before = test::allocation_count();
  for (const auto& scan : scans) {
    (void)matcher->match(*scan);
    matcher->exclude(std::span<const core::Vec2>(&place, 1));
  }
  EXPECT_EQ(test::allocation_count() - before, 0U);
}

TEST(ScanMatcher, ABadScanOrTimeGoingBackStartsOver) {
  const sim::Scene scene = room();
  Caster caster;
  ScanMatcher matcher;
  (void)matcher.match(caster.cast(scene, {}, 1.0));
  EXPECT_EQ(matcher.match(caster.cast(scene, {}, 0.5)).status, MatchStatus::kNoReference);
  core::LaserScan bad = caster.cast(scene, {}, 2.0);
  bad.angle_increment = 0.0;
  EXPECT_EQ(matcher.match(bad).status, MatchStatus::kNoReference);
  (void)matcher.match(caster.cast(scene, {}, 3.0));
  EXPECT_EQ(matcher.match(caster.cast(scene, {}, 5.0)).status, MatchStatus::kNoReference);  // a 2 s gap
  EXPECT_EQ(matcher.match(caster.cast(scene, {}, 5.1)).status, MatchStatus::kMatched);
}

}  // namespace
}  // namespace robogame::perception

namespace robogame::perception {
namespace {

// The tracker with the robot's motion from the scans: a bystander stands 2.2 m from a robot that turns once
// on the spot at 1 rad/s without odometry; they leave the 240 deg view for 2.1 s and come back. With the
// matched motion they stand still in the tracker's frame and get their id back from the memory of dropped
// tracks; with the laser taken as static they swept round the robot at 2.2 m/s, left at one edge of the view
// and came back at the other: a new id.
struct TurnRun {
  std::uint32_t id_before = 0;  // the bystander's track before the turn (0: none)
  std::uint32_t id_after = 0;   // ... after it
};

TurnRun turn_past_a_bystander(bool ego_motion) {
  sim::Scene scene = room();
  scene.circles.push_back({{-2.0, -1.0}, 0.15});  // a pillar behind the robot
  sim::WalkingPerson bystander;
  const core::Vec2 where{2.0, -0.9};
  bystander.set_state(where, (-where).angle(), 0.0);  // facing the robot: both legs in view
  bystander.add_to(scene);
  Params params;
  params.leg_model = &leg_model::builtin_leg_model();
  auto tracker = std::make_unique<PersonTracker>(params);
  auto ego = std::make_unique<EgoMotion>(params.ego_motion);
  Caster caster;
  const auto heading_at = [](double t) {
    // Still for 2 s, one whole turn at 1 rad/s, still again.
    return std::clamp(t - 2.0, 0.0, 2.0 * core::kPi);
  };
  TurnRun run;
  for (int k = 0; k < 100; ++k) {
    const double t = 0.1 * k;
    const core::LaserScan& scan = caster.cast(scene, {0.0, 0.0, heading_at(t)}, t);
    const core::Pose2 pose = ego_motion ? ego->advance(scan) : core::Pose2{};
    EXPECT_EQ(tracker->process(scan, pose), ScanStatus::kOk);
    if (ego_motion) {
      ego->exclude_tracked(*tracker);
    }
    // At t = 1.9 s and 8.5 s the robot faces its start heading: the tracker's frame is the world's either
    // way.
    if (k == 19 || k == 85) {
      for (const PersonEstimate& p : tracker->people()) {
        if (core::distance(p.position, where) < 0.4) {
          (k == 19 ? run.id_before : run.id_after) = p.track_id;
        }
      }
    }
  }
  return run;
}

TEST(EgoMotion, ABystanderWhoLeavesTheViewWhileTheRobotTurnsKeepsTheirId) {
  const TurnRun with = turn_past_a_bystander(true);
  EXPECT_NE(with.id_before, 0U);
  EXPECT_EQ(with.id_after, with.id_before);
  const TurnRun without = turn_past_a_bystander(false);
  EXPECT_NE(without.id_before, 0U);
  EXPECT_NE(without.id_after, without.id_before);
}

}  // namespace
}  // namespace robogame::perception
