#pragma once
// A minimal world for running the service without a robot: it integrates the commanded body velocity into
// an odometry pose and reports every device as present and fresh. It has no laser scans. Without a player
// nobody is there, so the game never starts: the loop, the timing and the shutdown path run end to end.
// With the scripted player (BuiltinPlayerParams::enabled, `robogame --builtin-world --builtin-player`) a
// person stands in front of the robot, takes the ball a little after the robot has started roaming or
// approaching, walks round a circle while the robot evaluates (so the case base learns several places),
// and hands the ball back after a time in Evaluate that changes from game to game (some games win the
// first evaluation period, some lose periods first): the service plays real games, so its case base and
// game history (the store) have something to keep. The simulated world with people who move lives in
// robogame-sim.

#include <array>
#include <cstddef>

#include "app/robogame/devices.hpp"
#include "firmware/perception/person.hpp"

namespace robogame::app {

struct BuiltinPlayerParams {
  bool enabled = false;
  double distance_m = 1.5;    // where the player stands, straight ahead of the robot, when a game can start
  double take_after_s = 2.0;  // in Roam or Approach this long: the player takes the ball
  // Time in Evaluate before the ball comes back, for games 1, 2, 3, 1, ... (the evaluation period is 20 s:
  // 25 s loses the first period, 45 s the first two).
  std::array<double, 3> return_after_s = {5.0, 25.0, 45.0};
  double circle_radius_m = 0.8;  // the walk in Evaluate: round the spot where the game started
  double circle_rate = 0.3;      // rad/s (0.24 m/s on the circle)
};

class BuiltinWorld final : public Devices {
 public:
  explicit BuiltinWorld(const BuiltinPlayerParams& player = {}) : player_params_(player) {}
  void read(core::TimePoint now, controller::Inputs& in) override;
  void write(core::TimePoint now, const controller::Outputs& out) override;

  const core::Pose2& pose() const { return pose_; }
  // Balls handed back by the scripted player.
  std::size_t balls_returned() const { return returned_; }

 private:
  void place_player();
  void script(core::TimePoint now, const controller::Outputs& out);

  BuiltinPlayerParams player_params_;
  core::Pose2 pose_;
  core::Twist2 twist_;
  core::TimePoint last_{};
  bool started_ = false;

  perception::PersonEstimate person_;
  core::Vec2 spot_;  // where the player stood when the game started
  bool ball_in_cup_ = true;
  game::State state_ = game::State::kRoam;
  core::TimePoint state_since_{};
  std::size_t returned_ = 0;
};

}  // namespace robogame::app
