// A player who does not come to the robot: they stand motionless at a random free place in the lab, and
// the roaming robot has to find them, approach and offer the ball (issue 15, item 5). The whole pipeline:
// simulated laser, the real tracker, the real game.

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "app/robogame-sim/experiments/game_probe.hpp"
#include "app/robogame-sim/sim/scene.hpp"
#include "app/robogame-sim/sim/world.hpp"
#include "firmware/cbr/case_base.hpp"

namespace robogame::sim {
namespace {

// Far enough from the robot's start that the robot has to roam to find them.
constexpr double kMinDistanceFromRobot = 1.5;

TEST(WaitingPlayer, StandsStillWithLegsSideBySideUntilTheRobotOffers) {
  const Scene lab = default_scene();
  World world(lab, WorldParams{}, waiting_parts(), 3);
  const core::Pose2 spot = random_waiting_pose(lab, lab.robot_start.position, kMinDistanceFromRobot, 3);
  EXPECT_TRUE(lab.inside(spot.position, 0.7));
  EXPECT_FALSE(lab.collides(spot.position, 0.7));
  EXPECT_GE(core::distance(spot.position, lab.robot_start.position), kMinDistanceFromRobot);
  // The robot stands 1.5 m away with its back to them for 20 s: a wandering player would grow curious
  // after 6 s and come; this one stays.
  const core::Vec2 robot_at = spot.position + core::unit_vector(spot.heading) * 1.5;
  world.place({robot_at, spot.heading}, spot);
  double farthest = 0.0;
  double widest_fore_aft = 0.0;
  for (int i = 0; i < 1000; ++i) {
    world.step({});
    farthest = std::max(farthest, core::distance(world.person().pose().position, spot.position));
    const auto legs = world.person().legs();
    const core::Vec2 between = legs[0].centre - legs[1].centre;
    widest_fore_aft = std::max(widest_fore_aft, std::abs(between.dot(core::unit_vector(spot.heading))));
  }
  EXPECT_LT(farthest, 0.02);         // the sway only
  EXPECT_LT(widest_fore_aft, 0.01);  // side by side
  EXPECT_EQ(world.player().phase(), PlayerPhase::kWandering);

  // Facing them within reach, still: the invitation, which they take.
  world.place({spot.position + core::unit_vector(spot.heading) * 0.7, spot.heading + core::kPi}, spot);
  bool taken = false;
  for (int i = 0; i < 500 && !taken; ++i) {
    taken = world.step({}).ball_taken;
  }
  EXPECT_TRUE(taken);
}

// One seed: the lab, the robot at its usual start, the player waiting at a random free place (drawn from
// the seed), the controller roaming with the seed. Returns the simulated second at which the robot first
// offered the ball in Approach (the game's state for it), standing in front of the player within 1 m, or
// a negative value when it did not within `limit_s`.
double seconds_to_offer(std::uint64_t seed, double limit_s) {
  auto cases = std::make_unique<cbr::CaseBaseStorage<1024>>();
  SimGameSettings g;
  g.seed = seed;
  auto ctrl = make_controller(g, *cases);
  WorldParams wp;
  wp.evaluation_period_s = evaluation_period_s(g);
  wp.avoid_s = avoid_s(g);
  const Scene lab = default_scene();
  World world(lab, wp, waiting_parts(), seed);
  const core::Pose2 spot = random_waiting_pose(lab, lab.robot_start.position, kMinDistanceFromRobot, seed);
  world.place(lab.robot_start, spot);
  const double offer_within_m = ctrl->params().game.approach_distance_m + 0.3;
  controller::Outputs out;
  const auto ticks = static_cast<int>(limit_s / wp.tick_s + 0.5);
  for (int i = 0; i < ticks; ++i) {
    const WorldEvents ev = world.step(out.command);
    controller::Inputs in = world.inputs();
    in.player_id = 1;
    ctrl->step(in, out);
    const bool offering = out.telemetry.state == game::State::kApproach && world.robot_offers_ball() &&
                          world.person_distance() <= offer_within_m;
    if (offering || ev.ball_taken) {
      return world.time_s();
    }
  }
  return -1.0;
}

TEST(WaitingPlayer, TheRoamingRobotFindsThemAndOffersTheBallWithinAMinute) {
  constexpr double kLimitS = 60.0;
  int offered = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const double t = seconds_to_offer(seed, kLimitS);
    const core::Pose2 spot = random_waiting_pose(default_scene(), default_scene().robot_start.position,
                                                 kMinDistanceFromRobot, seed);
    if (t >= 0.0) {
      ++offered;
      std::printf("waiting player, seed %2d at (%.2f, %.2f): offered after %.1f s\n", static_cast<int>(seed),
                  spot.position.x, spot.position.y, t);
    } else {
      std::printf("waiting player, seed %2d at (%.2f, %.2f): not offered within %.0f s\n",
                  static_cast<int>(seed), spot.position.x, spot.position.y, kLimitS);
    }
  }
  EXPECT_GE(offered, 9) << "seeds in which the ball was offered within " << kLimitS << " s";
}

}  // namespace
}  // namespace robogame::sim
