// The shared world library: whole-scan casting against one ray at a time, its cost, and the gait.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "app/robogame-sim/world/gait.hpp"
#include "app/robogame-sim/world/geometry.hpp"
#include "app/robogame-sim/world/laser_model.hpp"
#include "app/robogame-sim/world/scene.hpp"
#include "firmware/core/angles.hpp"

namespace robogame::sim {
namespace {

// Every beam of the fast cast equals ray_cast over all objects, bit for bit, on random scenes seen from
// random poses: inside and outside rooms, next to walls, on segment lines and end points, inside circles.
void expect_exact(const LaserParams& params, std::uint32_t seed, int scenes) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-4.0, 4.0);
  std::uniform_real_distribution<double> small(0.01, 0.4);
  std::uniform_real_distribution<double> ang(-3.5, 3.5);
  LaserModel laser(params, 1);
  std::vector<double> fast(params.steps);
  for (int k = 0; k < scenes; ++k) {
    std::vector<Segment> segments;
    std::vector<Circle> circles;
    for (int i = 0; i < 12; ++i) {
      segments.push_back({{pos(rng), pos(rng)}, {pos(rng), pos(rng)}});
      circles.push_back({{pos(rng), pos(rng)}, small(rng)});
    }
    core::Pose2 pose{pos(rng), pos(rng), ang(rng)};
    if (k % 4 == 1) {
      pose.position = segments[0].a;  // on an end point
    } else if (k % 4 == 2) {
      pose.position = segments[1].a + (segments[1].b - segments[1].a) * 0.37;  // on a segment
    } else if (k % 4 == 3) {
      pose.position = circles[0].centre;  // inside a circle
    }
    laser.cast(pose, segments, circles, fast);
    for (std::size_t i = 0; i < params.steps; ++i) {
      // The same direction vector as the laser builds it: its beam in the laser frame, turned once.
      const core::Vec2 u =
          core::unit_vector(params.angle_min + static_cast<double>(i) * params.angle_increment);
      const double c = std::cos(pose.heading);
      const double s = std::sin(pose.heading);
      const core::Vec2 dir{c * u.x - s * u.y, s * u.x + c * u.y};
      ASSERT_EQ(fast[i], ray_cast(pose.position, dir, segments, circles)) << "scene " << k << " beam " << i;
    }
  }
}

TEST(LaserModel, CastsExactlyAsOneRayAtATime) {
  expect_exact(LaserParams{}, 3, 400);  // the URG-04LX: 240 degrees
}

TEST(LaserModel, CastsExactlyWithAFullCircleOfBeams) {
  LaserParams full;
  full.steps = 1024;
  full.angle_min = -core::kPi;
  full.angle_increment = core::kTwoPi / 1024.0;
  expect_exact(full, 5, 100);
  LaserParams narrow;  // a few widely spaced beams: the margin is wide in angle
  narrow.steps = 9;
  narrow.angle_min = -1.0;
  narrow.angle_increment = 0.25;
  expect_exact(narrow, 9, 400);
}

TEST(LaserModel, TestsOnlyTheBeamsAnObjectCovers) {
  Scene room;  // the lab room's size: four walls, a box and five posts
  for (const Segment& s :
       {Segment{{0, 0}, {7, 0}}, Segment{{7, 0}, {7, 6}}, Segment{{7, 6}, {0, 6}}, Segment{{0, 6}, {0, 0}},
        Segment{{0, 4.9}, {1.6, 4.9}}, Segment{{1.6, 4.9}, {1.6, 6}}}) {
    room.segments.push_back(s);
  }
  for (const core::Vec2 c : {core::Vec2{5.6, 0.6}, {6.6, 0.6}, {5.6, 1.4}, {6.6, 1.4}, {3.5, 5.3}}) {
    room.circles.push_back({c, 0.05});
  }
  LaserModel laser(LaserParams{}, 2);
  core::LaserScan scan;
  laser.scan({2.0, 3.0, 0.3}, room.segments, room.circles, core::time_from_ns(1), scan);
  const std::uint64_t all_pairs = 682U * (room.segments.size() + room.circles.size());
  EXPECT_LT(laser.counters().ray_tests * 4, all_pairs);  // under a quarter of beams x objects
  EXPECT_GE(laser.counters().ray_tests, 682U);           // every beam met at least one wall
}

TEST(Gait, StandingLegsSideBySideWalkingLegsSwingInTurn) {
  const GaitParams gait;
  WalkingPerson p(gait);
  p.set_state({1.0, 2.0}, core::kPi / 2, 0.0);  // facing +y
  const auto standing = p.legs();
  EXPECT_NEAR(standing[0].centre.x, 1.0 - gait.hip_half_width_m, 1e-12);  // left of a person facing +y
  EXPECT_NEAR(standing[1].centre.x, 1.0 + gait.hip_half_width_m, 1e-12);
  EXPECT_NEAR(standing[0].centre.y, 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(standing[0].radius, gait.leg_radius_m);
  // Half a step on at 1 m/s: the legs are a full swing apart along the walking direction, in opposite
  // directions, and swap after one more step.
  p.set_state({1.0, 2.0 + gait.stride_m / 2}, core::kPi / 2, 1.0);
  const auto mid = p.legs();
  const double swing = std::min(gait.max_swing_m, gait.swing_per_speed * 1.0);
  EXPECT_NEAR(mid[0].centre.y - p.position().y, swing, 1e-9);
  EXPECT_NEAR(mid[1].centre.y - p.position().y, -swing, 1e-9);
  p.set_state({1.0, 2.0 + 1.5 * gait.stride_m}, core::kPi / 2, 1.0);
  const auto next = p.legs();
  EXPECT_NEAR(next[0].centre.y - p.position().y, -swing, 1e-9);
  Scene scene;
  p.add_to(scene);
  ASSERT_EQ(scene.circles.size(), 2U);
  EXPECT_EQ(scene.circles[1].centre, next[1].centre);
}

}  // namespace
}  // namespace robogame::sim
