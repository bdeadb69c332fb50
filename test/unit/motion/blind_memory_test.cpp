#include "firmware/motion/blind_memory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "firmware/core/angles.hpp"
#include "firmware/motion/envelope.hpp"
#include "firmware/motion/stall.hpp"
#include "test/support/alloc_counter.hpp"

namespace robogame::motion {
namespace {

const core::TimePoint kT0 = core::time_from_ns(5'000'000'000);

core::TimePoint at(double s) {
  return kT0 + core::Duration(static_cast<std::int64_t>(s * 1e9));
}

// A wall across the robot's path 0.8 m ahead, as a scan's points in the robot frame.
std::vector<core::Vec2> wall_ahead() {
  std::vector<core::Vec2> w;
  for (int i = -20; i <= 20; ++i) {
    w.push_back({0.8, 0.02 * i});
  }
  return w;
}

// The robot facing the wall, and turned round on the spot: its new scan sees nothing of the wall.
const core::Pose2 kFacingWall{1.0, 2.0, 0.3};
const core::Pose2 kTurned{1.0, 2.0, 0.3 + core::kPi};

// The memory after the scan of the wall ahead, taken before the robot turned round, at 0.1 s.
void remember_wall_then_turn(const EnvelopeParams& env, BlindMemory& memory) {
  memory.on_new_scan(env.memory, env.laser_half_fov_rad, wall_ahead(), kFacingWall, kTurned, at(0.1));
}

TEST(BlindMemory, AWallTheRobotTurnedItsBackOnStopsItBackingIntoIt) {
  const EnvelopeParams env;
  BlindMemory memory;
  const auto wall = wall_ahead();
  const core::Pose2& turned = kTurned;
  remember_wall_then_turn(env, memory);
  EXPECT_EQ(memory.size(), wall.size() / 2 + 1);  // every second point
  core::FixedVector<core::Vec2, BlindMemory::kCapacity> obstacles;
  ASSERT_TRUE(memory.append_in_robot_frame(turned, obstacles));
  for (const core::Vec2 p : obstacles) {
    EXPECT_NEAR(p.x, -0.8, 1e-9);  // behind the robot now
  }
  // Backing towards it, 0.33 m nearer: 0.47 m to the wall, 0.19 m free beyond the swept radius, 0.04 m
  // beyond the stop distance: the brake cap sqrt(2 * 0.8 * 0.04) = 0.25 m/s is below the blind cap.
  auto nearer = [](double d) {
    return core::Pose2{1.0 + d * std::cos(0.3), 2.0 + d * std::sin(0.3), 0.3 + core::kPi};
  };
  obstacles.clear();
  ASSERT_TRUE(memory.append_in_robot_frame(nearer(0.33), obstacles));
  EnvelopeContext ctx;
  ctx.obstacles = obstacles.span();
  const EnvelopeResult slow = apply_envelope(env, ctx, {-0.3, 0.0, 0.0});
  EXPECT_NE(slow.flags & kEnvObstacleSlow, 0U);
  EXPECT_NEAR(slow.twist.vx, -std::sqrt(2.0 * env.obstacle_brake_decel * 0.04), 1e-3);
  // Within the stop distance it does not move towards the wall at all.
  obstacles.clear();
  ASSERT_TRUE(memory.append_in_robot_frame(nearer(0.4), obstacles));
  ctx.obstacles = obstacles.span();
  const EnvelopeResult stopped = apply_envelope(env, ctx, {-0.3, 0.0, 0.0});
  EXPECT_NE(stopped.flags & kEnvObstacleStop, 0U);
  EXPECT_EQ(stopped.twist.vx, 0.0);
  // Without the memory the same command only meets the blind-direction cap.
  const EnvelopeResult blind = apply_envelope(env, {}, {-0.3, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(blind.twist.vx, -0.3);
}

TEST(BlindMemory, AFeltPointBehindTheFlankStopsTheSidewaysMoveIntoItUntilSeenAgain) {
  // The base stalled moving left against a chair leg behind its left flank (never in the laser's view):
  // the felt points stop the same move on the following ticks; scans that do not see there keep them.
  const EnvelopeParams env;
  BlindMemory memory;
  const core::Pose2 odometry{1.0, 2.0, 0.3};
  const core::Twist2 left{0.0, 0.3, 0.0};
  core::FixedVector<core::Vec2, StallDetector::kMaxFeltPoints> felt;
  ASSERT_TRUE(
      StallDetector::felt_points(left, odometry, env.laser_half_fov_rad, env.robot_radius_m + 0.01, felt));
  for (const core::Vec2 p : felt) {
    ASSERT_TRUE(memory.add_felt(p, at(0.0)));
  }
  memory.on_new_scan(env.memory, env.laser_half_fov_rad, {}, odometry, odometry, at(0.1));
  EXPECT_EQ(memory.size(), felt.size());
  core::FixedVector<core::Vec2, BlindMemory::kCapacity> obstacles;
  ASSERT_TRUE(memory.append_in_robot_frame(odometry, obstacles));
  EnvelopeContext ctx;
  ctx.obstacles = obstacles.span();
  const EnvelopeResult r = apply_envelope(env, ctx, left);
  EXPECT_NE(r.flags & kEnvObstacleStop, 0U);
  EXPECT_EQ(r.twist.linear().norm(), 0.0);
  // Moving off to the right, away from them, is free.
  EXPECT_DOUBLE_EQ(apply_envelope(env, ctx, {0.0, -0.3, 0.0}).twist.vy, -0.3);
  // Turned round so that the laser looks there (and sees nothing): forgotten.
  const core::Pose2 facing{1.0, 2.0, 0.3 + 2.6};
  memory.on_new_scan(env.memory, env.laser_half_fov_rad, {}, odometry, facing, at(0.2));
  EXPECT_EQ(memory.size(), 0U);
}

TEST(BlindMemory, AWallSeenMinutesAgoIsStillThere) {
  // The robot stands facing the player for two minutes with its back to a wall it saw on the way in: the
  // wall is still remembered and still brakes it.
  const EnvelopeParams env;
  BlindMemory memory;
  const core::Pose2& turned = kTurned;
  remember_wall_then_turn(env, memory);
  const std::size_t remembered = memory.size();
  ASSERT_GT(remembered, 0U);
  const std::vector<core::Vec2> nothing;
  for (int s = 1; s <= 120; ++s) {
    memory.on_new_scan(env.memory, env.laser_half_fov_rad, nothing, turned, turned, at(0.1 + s));
  }
  EXPECT_EQ(memory.size(), remembered);
  core::FixedVector<core::Vec2, BlindMemory::kCapacity> obstacles;
  ASSERT_TRUE(memory.append_in_robot_frame(turned, obstacles));
  // 0.8 m behind: the robot's swept disc (0.28 m) has 0.52 m before it.
  EXPECT_NEAR(free_distance(obstacles.span(), {-1.0, 0.0}, env.robot_radius_m + env.corridor_margin_m), 0.52,
              1e-6);
}

TEST(BlindMemory, ForgetsWhatIsInViewTooFarOrTooOld) {
  const EnvelopeParams env;
  BlindMemory memory;
  const auto wall = wall_ahead();
  const core::Pose2 pose{};
  // Still facing the wall: the new scan covers it, nothing is remembered.
  memory.on_new_scan(env.memory, env.laser_half_fov_rad, wall, pose, pose, at(0.1));
  EXPECT_EQ(memory.size(), 0U);
  // Turned round: remembered; turned back: in view again, forgotten.
  const core::Pose2 turned{0.0, 0.0, core::kPi};
  memory.on_new_scan(env.memory, env.laser_half_fov_rad, wall, pose, turned, at(0.2));
  ASSERT_GT(memory.size(), 0U);
  memory.on_new_scan(env.memory, env.laser_half_fov_rad, {}, turned, pose, at(0.3));
  EXPECT_EQ(memory.size(), 0U);
  // Remembered, then the robot drives 2 m away from it: farther than radius_m.
  memory.on_new_scan(env.memory, env.laser_half_fov_rad, wall, pose, turned, at(0.4));
  ASSERT_GT(memory.size(), 0U);
  memory.on_new_scan(env.memory, env.laser_half_fov_rad, {}, turned, core::Pose2{-2.0, 0.0, core::kPi},
                     at(0.5));
  EXPECT_EQ(memory.size(), 0U);
  // Remembered, then older than max_age_s.
  memory.on_new_scan(env.memory, env.laser_half_fov_rad, wall, pose, turned, at(1.0));
  ASSERT_GT(memory.size(), 0U);
  memory.on_new_scan(env.memory, env.laser_half_fov_rad, {}, turned, turned,
                     at(1.0 + env.memory.max_age_s - 1.0));
  EXPECT_GT(memory.size(), 0U);
  memory.on_new_scan(env.memory, env.laser_half_fov_rad, {}, turned, turned,
                     at(1.0 + env.memory.max_age_s + 0.1));
  EXPECT_EQ(memory.size(), 0U);
  // Disabled: nothing is kept.
  EnvelopeParams off = env;
  off.memory.enabled = false;
  memory.on_new_scan(off.memory, off.laser_half_fov_rad, wall, pose, turned, at(2.0));
  EXPECT_EQ(memory.size(), 0U);
}

TEST(BlindMemory, StaysWithinItsCapacityWithoutAllocating) {
  const EnvelopeParams env;
  BlindMemory memory;
  std::vector<core::Vec2> many;
  for (int i = 0; i < 700; ++i) {
    many.push_back({1.0, -0.35 + 0.001 * i});
  }
  const core::Pose2 pose{};
  const core::Pose2 turned{0.0, 0.0, core::kPi};
  const auto before = test::allocation_count();
  for (int k = 0; k < 10; ++k) {
    memory.on_new_scan(env.memory, env.laser_half_fov_rad, many, pose, turned, at(0.1 * k));
  }
  EXPECT_EQ(test::allocation_count(), before);
  EXPECT_EQ(memory.size(), BlindMemory::kCapacity);
  EXPECT_EQ(memory.dropped(), 10U * 350U - BlindMemory::kCapacity);
  core::FixedVector<core::Vec2, 8> small;
  EXPECT_FALSE(memory.append_in_robot_frame(turned, small));
  EXPECT_EQ(small.size(), 8U);
}

}  // namespace
}  // namespace robogame::motion
