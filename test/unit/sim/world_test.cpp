// The simulated world: ray casting, the laser's geometry and noise, scenes, the robot's limits and bumps,
// the ball's hand-over, determinism for a seed, and the real tracker finding the simulated person.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "app/robogame-sim/sim/person_body.hpp"
#include "app/robogame-sim/sim/robot_plant.hpp"
#include "app/robogame-sim/sim/scene.hpp"
#include "app/robogame-sim/sim/world.hpp"
#include "app/robogame-sim/world/geometry.hpp"
#include "app/robogame-sim/world/laser_model.hpp"
#include "firmware/perception/tracker.hpp"

namespace robogame::sim {
namespace {

TEST(SimGeometry, RayHitsSegmentAndCircle) {
  const Segment wall{{2.0, -1.0}, {2.0, 1.0}};
  EXPECT_NEAR(ray_segment({0, 0}, {1, 0}, wall), 2.0, 1e-12);
  EXPECT_EQ(ray_segment({0, 0}, {-1, 0}, wall), kNoHit);  // behind
  EXPECT_EQ(ray_segment({0, 0}, {0, 1}, wall), kNoHit);   // parallel
  EXPECT_EQ(ray_segment({0, 2}, {1, 0}, wall), kNoHit);   // passes beyond its end
  const Circle leg{{3.0, 0.0}, 0.06};
  EXPECT_NEAR(ray_circle({0, 0}, {1, 0}, leg), 2.94, 1e-12);
  EXPECT_EQ(ray_circle({0, 0}, {0, 1}, leg), kNoHit);
  EXPECT_EQ(ray_circle({3.0, 0.0}, {1, 0}, leg), kNoHit);  // from inside
  const Segment segs[] = {wall};
  const Circle circles[] = {leg};
  EXPECT_NEAR(ray_cast({0, 0}, {1, 0}, segs, circles), 2.0, 1e-12);
}

TEST(SimLaser, NoiselessScanOfARoomMatchesTheWalls) {
  Scene room;
  room.segments.clear();
  room.width_m = 4.0;
  room.depth_m = 4.0;
  room =
      parse_scene("[room]\nwidth_m = 4.0\ndepth_m = 4.0\n[robot]\nx=2\ny=2\n[person]\nx=3\ny=3\n", "t").scene;
  LaserParams p;
  p.sigma_near = 0.0;
  p.sigma_relative = 0.0;
  p.dropout = 0.0;
  p.mount = {};
  LaserModel laser(p, 1);
  core::LaserScan scan;
  laser.scan({2.0, 2.0, 0.0}, room.segments, {}, core::time_from_ns(5), scan);
  ASSERT_EQ(scan.count, 682);
  EXPECT_NEAR(scan.angle_min, -2.0862138, 1e-6);
  // The beam nearest straight ahead hits the wall at x = 4 (2 m away), the one at +90 degrees y = 4.
  const auto beam_at = [&](double a) {
    return static_cast<std::size_t>(std::lround((a - scan.angle_min) / scan.angle_increment));
  };
  const std::size_t ahead = beam_at(0.0);
  EXPECT_NEAR(scan.ranges[ahead], 2.0 / std::cos(scan.angle_of(ahead)), 1e-5);
  const std::size_t left = beam_at(1.5707963);
  EXPECT_NEAR(scan.ranges[left], 2.0 / std::sin(scan.angle_of(left)), 1e-5);
  // Every beam lands on the square's boundary.
  for (std::size_t i = 0; i < scan.count; ++i) {
    ASSERT_TRUE(scan.valid(i)) << i;
    const core::Vec2 hit = core::Vec2{2.0, 2.0} + core::unit_vector(scan.angle_of(i)) * scan.ranges[i];
    const double edge =
        std::min({std::abs(hit.x), std::abs(hit.y), std::abs(hit.x - 4), std::abs(hit.y - 4)});
    EXPECT_LT(edge, 1e-4) << i;
  }
}

TEST(SimLaser, FarWallsReadNoReturnAndDropoutsAreCounted) {
  const Scene big =
      parse_scene("[room]\nwidth_m = 20.0\ndepth_m = 20.0\n[robot]\nx=1\ny=10\n[person]\nx=3\ny=3\n", "t")
          .scene;
  LaserParams p;
  p.dropout = 0.2;
  LaserModel laser(p, 7);
  core::LaserScan scan;
  laser.scan({1.0, 10.0, 0.0}, big.segments, {}, core::time_from_ns(5), scan);
  const std::size_t ahead = static_cast<std::size_t>(std::lround(-scan.angle_min / scan.angle_increment));
  EXPECT_EQ(scan.ranges[ahead], 0.0F);  // the wall 19 m ahead is beyond 5.6 m
  std::size_t valid = 0;
  for (std::size_t i = 0; i < scan.count; ++i)
    valid += scan.valid(i) ? 1 : 0;
  // Of the beams with a return in range, about a fifth were dropped.
  const double share =
      static_cast<double>(laser.counters().dropouts) / static_cast<double>(laser.counters().dropouts + valid);
  EXPECT_GT(share, 0.1);
  EXPECT_LT(share, 0.3);
  // The wall 1 m behind-left (x = 0) is within range on the beams that look back at it.
  EXPECT_TRUE(scan.valid(0) || scan.valid(1) || scan.valid(2));
}

TEST(SimScene, DefaultSceneFileParsesAndBadScenesSayWhy) {
  const SceneLoadResult lab = load_scene_file(std::string(ROBOGAME_SOURCE_DIR) + "/config/scenes/lab.toml");
  ASSERT_TRUE(lab.ok()) << lab.errors.front();
  const Scene builtin = default_scene();
  EXPECT_EQ(lab.scene.segments.size(), builtin.segments.size());
  EXPECT_EQ(lab.scene.circles.size(), builtin.circles.size());
  EXPECT_DOUBLE_EQ(lab.scene.width_m, builtin.width_m);

  const SceneLoadResult bad = parse_scene(
      "[room]\nwidth_m = -3\ndepth_m = 4\ncolour = 1\n[[circle]]\nx = 1\ny = \"a\"\nradius = 0.1\n",
      "bad.toml");
  ASSERT_EQ(bad.errors.size(), 3U);
  EXPECT_NE(bad.errors[0].find("bad.toml:4: room.colour: unknown key"), std::string::npos) << bad.errors[0];
  EXPECT_NE(bad.errors[1].find("room.width_m: is -3"), std::string::npos) << bad.errors[1];
  EXPECT_NE(bad.errors[2].find("circle[0].y: must be a number"), std::string::npos) << bad.errors[2];
  EXPECT_FALSE(parse_scene("[room\n", "x").ok());
  EXPECT_FALSE(load_scene_file("/nonexistent/scene.toml").ok());
  const SceneLoadResult inside =
      parse_scene("[room]\nwidth_m=4\ndepth_m=4\n[robot]\nx=2\ny=2\n[[circle]]\nx=2\ny=2\nradius=0.3\n", "s");
  ASSERT_EQ(inside.errors.size(), 1U);
  EXPECT_NE(inside.errors[0].find("robot"), std::string::npos);
}

TEST(SimRobot, FollowsCommandWithinAccelerationLimitsAndStopsAtWalls) {
  const Scene room = default_scene();
  RobotPlantParams p;
  p.odom_linear_sigma = 0.0;
  p.odom_angular_sigma = 0.0;
  p.odom_scale_error = 0.0;
  RobotPlant robot(p, {2.0, 3.0, 0.0}, 3);
  double previous = 0.0;
  for (int i = 0; i < 50; ++i) {
    robot.step({0.6, 0.0, 0.0}, 0.02, room, {});
    EXPECT_LE(robot.twist().vx - previous, p.linear_accel * 0.02 + 1e-12);
    previous = robot.twist().vx;
  }
  EXPECT_NEAR(robot.twist().vx, 0.6, 1e-9);
  // Noise-free odometry equals the truth relative to the start.
  EXPECT_NEAR(robot.odometry().position.x, robot.pose().position.x - 2.0, 1e-9);
  // Driving on towards the wall at x = 7: the robot stops with its rim at the wall and counts bumps.
  for (int i = 0; i < 1000; ++i) {
    robot.step({0.6, 0.0, 0.0}, 0.02, room, {});
  }
  EXPECT_GT(robot.counters().bumps, 0U);
  EXPECT_LT(robot.pose().position.x, 7.0 - p.radius_m + 1e-9);
  EXPECT_GT(robot.pose().position.x, 7.0 - p.radius_m - 0.02);
  // Sideways works too (omni base): a pure vy command moves along y only.
  RobotPlant side(p, {2.0, 3.0, 0.0}, 3);
  for (int i = 0; i < 50; ++i) {
    side.step({0.0, 0.4, 0.0}, 0.02, room, {});
  }
  EXPECT_NEAR(side.pose().position.x, 2.0, 1e-9);
  EXPECT_GT(side.pose().position.y, 3.2);
}

TEST(SimRobot, OdometryDriftsWithNoise) {
  const Scene room = default_scene();
  RobotPlant robot(RobotPlantParams{}, {2.0, 3.0, 0.0}, 11);
  for (int i = 0; i < 300; ++i) {
    robot.step({0.3, 0.0, 0.4}, 0.02, room, {});
  }
  const core::Pose2 truth = core::Pose2{2.0, 3.0, 0.0}.relative(robot.pose());
  const double error = core::distance(truth.position, robot.odometry().position);
  EXPECT_GT(error, 1e-4);
  EXPECT_LT(error, 0.3);
}

TEST(SimPerson, LegsSwingWhileWalkingAndStandSideBySide) {
  const Scene room = default_scene();
  PersonBody body(PersonBodyParams{}, {3.0, 3.0, 0.0});
  auto legs = body.legs();
  EXPECT_NEAR(core::distance(legs[0].centre, legs[1].centre), 0.2, 1e-9);
  EXPECT_NEAR(legs[0].radius, 0.06, 1e-12);
  double min_gap_x = 1.0;
  double max_gap_x = -1.0;
  for (int i = 0; i < 150; ++i) {
    body.step({0.8, 0.0}, 0.0, 0.02, room);
    legs = body.legs();
    min_gap_x = std::min(min_gap_x, legs[0].centre.x - legs[1].centre.x);
    max_gap_x = std::max(max_gap_x, legs[0].centre.x - legs[1].centre.x);
  }
  EXPECT_LT(min_gap_x, -0.15);  // each leg in turn ahead
  EXPECT_GT(max_gap_x, 0.15);
  EXPECT_GT(body.pose().position.x, 5.0);
}

// A scripted player who always reaches for the cup while standing next to the robot.
TEST(SimPerson, BrakesForAStillRobotAheadAndStopsShortOfIt) {
  // Walking at 1 m/s straight at a robot that stands: the person slows in time and stops 0.25 m from its
  // rim, never touching it; walking past it (across) is not slowed.
  Scene room =
      parse_scene("[room]\nwidth_m = 8.0\ndepth_m = 4.0\n[robot]\nx=6\ny=2\n[person]\nx=1\ny=2\n", "t").scene;
  const Circle robot{{6.0, 2.0}, 0.23};
  constexpr double kGap = 0.25;
  PersonBody body(PersonBodyParams{}, core::Pose2{1.0, 2.0, 0.0});
  double closest = 1e9;
  for (int i = 0; i < 500; ++i) {
    const core::Vec2 v = brake_for({1.0, 0.0}, body.disc(), robot, kGap, body.braking_decel());
    body.step(v, 0.0, 0.02, room);
    closest = std::min(
        closest, core::distance(body.pose().position, robot.centre) - robot.radius - body.disc().radius);
  }
  EXPECT_GT(closest, kGap - 0.03);
  EXPECT_LT(closest, kGap + 0.05);
  EXPECT_LT(body.velocity().norm(), 0.05);
  const core::Vec2 across = brake_for({0.0, 1.0}, body.disc(), robot, kGap, body.braking_decel());
  EXPECT_NEAR(across.y, 1.0, 1e-12);
  // Already inside the gap: nothing more towards the robot, backing off is kept.
  const Circle close_body{{5.5, 2.0}, 0.2};
  EXPECT_LE(brake_for({0.5, 0.0}, close_body, robot, kGap, 1.2).x, 1e-12);
  EXPECT_NEAR(brake_for({-0.5, 0.0}, close_body, robot, kGap, 1.2).x, -0.5, 1e-12);
}

TEST(SimWorld, BallIsTakenWithinReachAndReturnedAtTheCup) {
  Scene room = default_scene();
  room.robot_start = {3.0, 3.0, 0.0};
  room.person_start = {3.55, 3.0, 3.14159};
  WorldParams wp;
  wp.evaluation_period_s = 1.0;
  SkillParts parts = skilled_parts();
  parts.periods_needed = 0.0;
  World world(room, wp, parts, 5);
  EXPECT_TRUE(world.ball_in_cup());
  EXPECT_TRUE(world.inputs().ball_in_cup);
  // The player wanders first (2 s), then reaches for the ball; it must be taken after the dwell time.
  int taken_tick = -1;
  int returned_tick = -1;
  for (int i = 0; i < 3000 && returned_tick < 0; ++i) {
    const WorldEvents ev = world.step({});
    if (ev.ball_taken) {
      taken_tick = i;
      EXPECT_FALSE(world.ball_in_cup());
      EXPECT_FALSE(world.inputs().ball_in_cup);
      EXPECT_LE(world.person_distance(), wp.robot.radius_m + parts.reach_m + 1e-9);
    }
    if (ev.ball_returned) {
      returned_tick = i;
      EXPECT_TRUE(world.ball_in_cup());
      EXPECT_LE(world.person_distance(), wp.robot.radius_m + parts.reach_m + 1e-9);
    }
  }
  ASSERT_GE(taken_tick, 0);
  ASSERT_GT(returned_tick, taken_tick);
  // The return needs the retreat, the robot's 3 s avoid and the scripted periods (0 here) at least.
  EXPECT_GE((returned_tick - taken_tick) * wp.tick_s, 1.5);
}

// The robot offers the ball only by facing the person and waiting (the paper's Approach): a robot that
// spins or drives about is never relieved of it; from one that stands, the ball is taken in front of it
// (a player finds a robot standing with its back to them and goes round to its front).
TEST(SimWorld, TheBallIsTakenOnlyFromARobotThatOffersIt) {
  struct Case {
    const char* name;
    double heading;
    core::Twist2 command;
    bool taken;
  };
  const Case cases[] = {{"facing, still", 0.0, {}, true},
                        {"back turned, still", 3.14159, {}, true},
                        {"spinning", 0.0, {0.0, 0.0, 1.0}, false},
                        {"driving a circle", 0.0, {0.3, 0.0, 0.3}, false}};
  for (const Case& c : cases) {
    Scene room = default_scene();
    room.robot_start = {3.0, 3.0, c.heading};
    room.person_start = {3.55, 3.0, 3.14159};
    WorldParams wp;
    World world(room, wp, skilled_parts(), 5);
    bool taken = false;
    for (int i = 0; i < 2000 && !taken; ++i) {
      taken = world.step(c.command).ball_taken;  // the player walks up to the robot and reaches for it
    }
    EXPECT_EQ(taken, c.taken) << c.name;
    if (taken) {
      const core::Pose2 rel = world.person_in_robot_frame();
      EXPECT_LE(std::abs(std::atan2(rel.position.y, rel.position.x)), wp.offer_bearing_rad) << c.name;
    }
  }
}

// When the robot gives a game up, the player puts the ball back, and that return says so.
TEST(SimWorld, APlayerToldTheRobotGaveUpPutsTheBallBack) {
  Scene room = default_scene();
  room.robot_start = {3.0, 3.0, 0.0};
  room.person_start = {3.55, 3.0, 3.14159};
  WorldParams wp;
  SkillParts parts = skilled_parts();
  parts.periods_needed = 100.0;  // would never hand it back in play
  World world(room, wp, parts, 5);
  world.robot_ended_game();  // ball in the cup: nothing to put back
  bool taken = false;
  for (int i = 0; i < 1000 && !taken; ++i) {
    taken = world.step({}).ball_taken;
  }
  ASSERT_TRUE(taken);
  for (int i = 0; i < 250; ++i) {
    ASSERT_FALSE(world.step({}).ball_returned);
  }
  world.robot_ended_game();
  WorldEvents back;
  for (int i = 0; i < 1500 && !back.ball_returned; ++i) {
    back = world.step({});
  }
  ASSERT_TRUE(back.ball_returned);
  EXPECT_TRUE(back.put_back);
  EXPECT_TRUE(world.ball_in_cup());
}

TEST(SimWorld, TheBallStaysWithAPlayerWhoIsNotYetAble) {
  Scene room = default_scene();
  room.robot_start = {3.0, 3.0, 0.0};
  room.person_start = {3.55, 3.0, 3.14159};
  WorldParams wp;
  wp.evaluation_period_s = 10.0;
  SkillParts parts = skilled_parts();
  parts.periods_needed = 2.0;   // not before 3 + 20 s after taking it
  parts.handback_spread = 0.0;  // the same time in every game
  World world(room, wp, parts, 5);
  double taken_at = -1.0;
  double returned_at = -1.0;
  for (int i = 0; i < 3000 && returned_at < 0; ++i) {
    const WorldEvents ev = world.step({});
    if (ev.ball_taken)
      taken_at = world.time_s();
    if (ev.ball_returned)
      returned_at = world.time_s();
  }
  ASSERT_GT(taken_at, 0.0);
  ASSERT_GT(returned_at, 0.0);
  EXPECT_GE(returned_at - taken_at, 23.0);
}

TEST(SimWorld, SameSeedSameRunOtherSeedOtherRun) {
  auto run = [](std::uint64_t seed) {
    World world(default_scene(), WorldParams{}, parts_at(0.5), seed);
    double sum = 0.0;
    for (int i = 0; i < 500; ++i) {
      const double t = world.time_s();
      world.step({0.2 * std::sin(t), 0.1 * std::cos(0.5 * t), 0.3 * std::sin(0.3 * t)});
      if (world.inputs().new_scan != nullptr) {
        for (std::size_t b = 0; b < world.last_scan().count; ++b) {
          sum += world.last_scan().ranges[b] * static_cast<double>(b % 7);
        }
      }
    }
    return std::make_tuple(sum, world.person().pose().position.x, world.robot().odometry().position.y);
  };
  EXPECT_EQ(run(42), run(42));
  EXPECT_NE(std::get<0>(run(42)), std::get<0>(run(43)));
}

// The real tracker on the simulated scans: the walking person becomes a confirmed track close to the truth.
TEST(SimWorld, RealTrackerFollowsTheSimulatedPerson) {
  Scene room = default_scene();
  room.robot_start = {1.5, 3.0, 0.0};
  room.person_start = {4.5, 3.0, 3.14159};
  World world(room, WorldParams{}, parts_at(0.5), 9);
  perception::Params pp;
  pp.laser_mount = world.params().laser.mount;
  static perception::PersonTracker tracker(pp);
  tracker.reset(pp);
  int scans_with_player = 0;
  double worst = 0.0;
  for (int i = 0; i < 1500; ++i) {  // 30 s: the player wanders about the room
    world.step({});
    const controller::Inputs in = world.inputs();
    if (in.new_scan == nullptr)
      continue;
    ASSERT_EQ(tracker.process(*in.new_scan, in.odometry), perception::ScanStatus::kOk);
    const std::size_t n = tracker.people().size();
    if (n == 0)
      continue;
    // The robot stands still, so odometry = world frame shifted by the start pose.
    double best = 1e9;
    for (const perception::PersonEstimate& p : tracker.people()) {
      const core::Vec2 world_pos = room.robot_start.transform(p.position);
      best = std::min(best, core::distance(world_pos, world.person().pose().position));
    }
    ++scans_with_player;
    if (i > 500)
      worst = std::max(worst, best);
  }
  EXPECT_GT(scans_with_player, 150);  // of 300 scans
  EXPECT_LT(worst, 0.5);
}

}  // namespace
}  // namespace robogame::sim
