// The simulated people near a robot they can see: a bystander walks round it at a personal distance, nobody
// walks their body into it (also not sliding along furniture), and a player who comes for the ball or
// brings it back stops at arm's length, the cup within reach and the bodies apart.

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "app/robogame-sim/sim/bystander.hpp"
#include "app/robogame-sim/sim/person_body.hpp"
#include "app/robogame-sim/sim/player.hpp"
#include "app/robogame-sim/sim/scene.hpp"
#include "app/robogame-sim/sim/world.hpp"

namespace robogame::sim {
namespace {

constexpr double kTick = 0.02;

Scene empty_room() {
  return parse_scene("[room]\nwidth_m = 10.0\ndepth_m = 4.0\n[robot]\nx=5\ny=2\n[person]\nx=1\ny=2\n", "t")
      .scene;
}

TEST(SimPeople, ABystanderWalksRoundAStillRobotInTheirWayAtAPersonalDistance) {
  // Walking at 0.8 m/s from (1, 2) to (9, 2) straight through where the robot stands at (5, 2): they pass
  // it, never nearer its rim than the personal distance (less a few centimetres of the body's lag).
  const Scene room = empty_room();
  const Circle robot{{5.0, 2.0}, 0.23};
  const BystanderParams bp;
  PersonBody body(PersonBodyParams{}, core::Pose2{1.0, 2.0, 0.0});
  double closest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 1000 && body.pose().position.x < 8.5; ++i) {
    const core::Vec2 to_goal = core::Vec2{9.0, 2.0} - body.pose().position;
    core::Vec2 v = to_goal * (0.8 / to_goal.norm());
    v = steer_around(v, body.disc(), robot, bp.personal_gap_m, bp.look_ahead_m);
    v = brake_for(v, body.disc(), robot, bp.robot_gap_m, body.braking_decel());
    body.step(v, v.angle(), kTick, room, &robot);
    closest = std::min(closest, core::distance(body.pose().position, robot.centre) - robot.radius - 0.2);
  }
  EXPECT_GT(body.pose().position.x, 8.5);  // past the robot, not held up in front of it
  EXPECT_GT(closest, bp.personal_gap_m - 0.05);
  // Walking away from it, or with it far off, nothing changes.
  const Circle near_body{{4.0, 2.0}, 0.2};
  const core::Vec2 away = steer_around({-0.8, 0.0}, near_body, robot, bp.personal_gap_m, bp.look_ahead_m);
  EXPECT_DOUBLE_EQ(away.x, -0.8);
  const Circle far_body{{0.5, 2.0}, 0.2};
  EXPECT_DOUBLE_EQ(steer_around({0.8, 0.0}, far_body, robot, 0.45, 2.5).x, 0.8);
}

TEST(SimPeople, NobodyWalksTheirBodyIntoTheRobotEvenSlidingAlongAWall) {
  // The person presses diagonally into the wall at y = 0 and slides along it towards the robot standing
  // 0.45 m from that wall: the slide stops at the robot's body. Without the robot as keep-out circle it
  // would slide into it.
  const Scene room = empty_room();
  const Circle robot{{4.0, 0.45}, 0.23};
  for (const bool keep_out : {true, false}) {
    PersonBody body(PersonBodyParams{}, core::Pose2{2.5, 0.21, 0.0});
    double closest = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 500; ++i) {
      body.step({0.7, -0.7}, 0.0, kTick, room, keep_out ? &robot : nullptr);
      closest = std::min(closest, core::distance(body.pose().position, robot.centre));
    }
    if (keep_out) {
      EXPECT_GE(closest, robot.radius + 0.2 - 1e-9);
    } else {
      EXPECT_LT(closest, robot.radius + 0.2);
    }
  }
}

TEST(SimPeople, APlayerComingForTheBallStopsAtArmsLength) {
  // The robot stands facing the player 1.5 m away and offers the ball: the player walks up, stops with
  // their centre player_cup_share of their reach beyond the rim (not body to body) and takes the ball.
  Scene room = default_scene();
  room.robot_start = {2.5, 3.0, 0.0};
  room.person_start = {4.0, 3.0, 3.14159};
  const WorldParams wp;
  const SkillParts parts = skilled_parts();
  World world(room, wp, parts, 5);
  double closest = std::numeric_limits<double>::infinity();
  bool taken = false;
  for (int i = 0; i < 3000 && !taken; ++i) {
    taken = world.step({}).ball_taken;
    closest = std::min(closest, world.person_distance());
  }
  ASSERT_TRUE(taken);
  const double arms_length = wp.robot.radius_m + wp.player_cup_share * parts.reach_m;
  EXPECT_GT(closest, arms_length - 0.03);
  EXPECT_LE(closest, wp.robot.radius_m + parts.reach_m);
  EXPECT_GT(closest, wp.robot.radius_m + wp.person.body_radius_m + wp.player_robot_gap_m + 0.05);
}

}  // namespace
}  // namespace robogame::sim
