// The player model's success lever: the effort a player spends on one evaluation period against the gap
// the robot keeps (docs/simulator.md, "Player models").

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "app/robogame-sim/sim/player.hpp"
#include "app/robogame-sim/sim/scene.hpp"

namespace robogame::sim {
namespace {

constexpr double kTick = 0.02;
constexpr double kPeriod = 20.0;
constexpr double kAvoid = 3.0;

// A player holding the ball in the middle of the lab, the robot standing `distance` ahead of them.
PlayerView view_at(double t, double distance) {
  PlayerView v;
  v.t = t;
  v.self = core::Pose2{{3.0, 3.0}, 0.0};
  v.robot = core::Pose2{{3.0 + distance, 3.0}, core::kPi};
  v.holding_ball = true;
  v.evaluation_period_s = kPeriod;
  v.avoid_s = kAvoid;
  return v;
}

// The share of `periods` evaluation periods in which the player sets off for a robot standing still at
// `distance`. The player's position is held, so no effort is used up: the share is that of the periods
// whose drawn effort covers the gap (the pauses of attention are switched off).
double share_setting_off(SkillParts parts, double distance, int periods, std::uint64_t seed) {
  const Scene scene = default_scene();
  parts.persistence = 1.0;  // no pause delays the decision
  PlayerModel player(parts, seed);
  player.on_ball_taken(0.0);
  int went = 0;
  for (int k = 0; k < periods; ++k) {
    // A second into period k: the effort was drawn on its first tick and the decision made at once.
    const double start = kAvoid + k * kPeriod;
    for (double t = start - 2 * kTick; t < start + 1.0; t += kTick) {
      player.decide(view_at(t, distance), scene, kTick);
    }
    went += player.going_for_robot() ? 1 : 0;
  }
  return static_cast<double>(went) / periods;
}

// The log-normal chance that the drawn effort covers `gap` (metres).
double covered(const SkillParts& parts, double gap) {
  return 0.5 * std::erfc(std::log(gap / parts.effort_m) / (parts.effort_spread * std::sqrt(2.0)));
}

TEST(SimPlayers, TheChanceToSetOffFallsWithTheRobotsDistanceAndRisesWithSkill) {
  constexpr int kPeriods = 400;
  const std::vector<double> distances{1.0, 1.5, 2.0, 2.5};
  for (const double skill : {0.0, 0.5, 1.0}) {
    const SkillParts parts = parts_at(skill);
    const double hand = PlayerView{}.robot_radius + parts.reach_m;
    double previous = 1.0;
    for (const double d : distances) {
      const double share = share_setting_off(parts, d, kPeriods, 11);
      // 400 draws: the binomial standard deviation is at most 0.025.
      EXPECT_NEAR(share, covered(parts, d - hand), 0.08) << "skill " << skill << " at " << d << " m";
      EXPECT_LE(share, previous + 0.05) << "skill " << skill << " at " << d << " m";
      previous = share;
    }
  }
  // Drawn, not fixed: the skilled player sometimes does not go for a robot 2.5 m away, the unskilled one
  // sometimes goes for one 1.5 m away, and at 1.5 m the skilled player goes far more often.
  const double skilled_far = share_setting_off(skilled_parts(), 2.5, kPeriods, 3);
  const double skilled = share_setting_off(skilled_parts(), 1.5, kPeriods, 3);
  const double unskilled = share_setting_off(unskilled_parts(), 1.5, kPeriods, 3);
  EXPECT_LT(skilled_far, 1.0);
  EXPECT_GT(unskilled, 0.0);
  EXPECT_GT(skilled, unskilled + 0.3);
  // The judged gap: beyond reach, plus the reaction time's worth of a receding robot.
  EXPECT_DOUBLE_EQ(PlayerModel::judged_gap(2.0, 0.8, 0.5, 0.4), 1.4);
  EXPECT_DOUBLE_EQ(PlayerModel::judged_gap(0.6, 0.8, -0.5, 0.4), 0.0);
}

TEST(SimPlayers, WalkingAfterTheRobotUsesTheEffortUpAndARetreatingRobotIsNotChased) {
  const Scene scene = default_scene();
  SkillParts parts = skilled_parts();
  parts.effort_m = 1.0;
  parts.effort_spread = 0.0;  // exactly 1 m of walking in every period
  parts.persistence = 1.0;    // no pauses
  PlayerModel player(parts, 5);
  player.on_ball_taken(0.0);
  // The robot stands 1.6 m away (0.82 m beyond reach): the player sets off.
  double t = 0.0;
  for (; t < kAvoid + 0.1; t += kTick) {
    player.decide(view_at(t, 1.6), scene, kTick);
  }
  ASSERT_TRUE(player.going_for_robot());
  EXPECT_DOUBLE_EQ(player.effort_left(), 1.0);
  // The player walks 0.6 m towards it while the robot backs away as fast: 0.4 m of effort is left.
  PlayerView v = view_at(t, 1.6);
  for (int i = 1; i <= 30; ++i) {
    v.t = t + i * kTick;
    v.self.position.x += 0.02;
    v.robot.position.x += 0.02;
    const PlayerAction a = player.decide(v, scene, kTick);
    EXPECT_GT(a.velocity.x, 0.0);
  }
  EXPECT_NEAR(player.effort_left(), 0.4, 1e-9);
  // Another 0.4 m and the effort is spent: the player stops chasing for the rest of the period and does
  // not walk towards the robot any more.
  for (int i = 31; i <= 51; ++i) {
    v.t = t + i * kTick;
    v.self.position.x += 0.02;
    v.robot.position.x += 0.02;
    player.decide(v, scene, kTick);
  }
  EXPECT_FALSE(player.going_for_robot());
  v.t += kTick;
  const PlayerAction spent = player.decide(v, scene, kTick);
  EXPECT_LE(spent.velocity.x, 0.2);
  // In the next period the effort is drawn anew, but a robot still backing away is not chased.
  PlayerModel other(parts, 5);
  other.on_ball_taken(0.0);
  PlayerView r = view_at(0.0, 1.2);
  for (double s = 0.0; s < kAvoid + 1.0; s += kTick) {
    r.t = s;
    r.robot.position.x += 0.3 * kTick;  // receding at 0.3 m/s
    other.decide(r, scene, kTick);
  }
  EXPECT_FALSE(other.going_for_robot());
  EXPECT_DOUBLE_EQ(other.effort_left(), 1.0);
}

}  // namespace
}  // namespace robogame::sim
