#include "app/robogame/builtin_world.hpp"

#include <cmath>
#include <numbers>

namespace robogame::app {

void BuiltinWorld::read(core::TimePoint now, controller::Inputs& in) {
  if (started_) {
    const double dt = core::to_seconds(now - last_);
    pose_.position += core::rotate(twist_.linear(), pose_.heading) * dt;
    pose_.heading = core::wrap_angle(pose_.heading + twist_.omega * dt);
  } else {
    state_since_ = now;
    place_player();
  }
  started_ = true;
  last_ = now;
  in.new_scan = nullptr;
  in.laser = {true, now};
  in.odometry = pose_;
  in.drives = {true, now};
  in.ball_in_cup = true;
  in.cup = {true, now};
  if (player_params_.enabled) {
    person_.stamp = now;
    in.person = &person_;
    in.ball_in_cup = ball_in_cup_;
  }
}

void BuiltinWorld::write(core::TimePoint now, const controller::Outputs& out) {
  twist_ = out.command;
  if (player_params_.enabled) {
    script(now, out);
  }
}

void BuiltinWorld::place_player() {
  // Straight ahead of the robot, facing it (odometry frame).
  person_ = perception::PersonEstimate{};
  person_.track_id = 1;
  person_.is_player = true;
  person_.position = pose_.position + core::rotate(core::Vec2{player_params_.distance_m, 0.0}, pose_.heading);
  person_.heading = core::wrap_angle(pose_.heading + std::numbers::pi);
  spot_ = person_.position;
}

void BuiltinWorld::script(core::TimePoint now, const controller::Outputs& out) {
  const game::State state = out.telemetry.state;
  if (state != state_) {
    state_ = state;
    state_since_ = now;
    if (state == game::State::kRoam) {
      place_player();  // after a game the player comes over again
    }
  }
  const double in_state = core::to_seconds(now - state_since_);
  switch (state) {
    case game::State::kRoam:
    case game::State::kApproach:
      if (ball_in_cup_ && in_state >= player_params_.take_after_s) {
        ball_in_cup_ = false;
      }
      break;
    case game::State::kEvaluate: {
      // Round the circle through the spot, starting there, heading along the walk.
      const double a = player_params_.circle_rate * in_state;
      const double r = player_params_.circle_radius_m;
      person_.position = spot_ + core::Vec2{r * std::sin(a), r * (1.0 - std::cos(a))};
      person_.velocity = core::Vec2{r * player_params_.circle_rate * std::cos(a),
                                    r * player_params_.circle_rate * std::sin(a)};
      person_.heading = core::wrap_angle(a);
      const double hold = player_params_.return_after_s[returned_ % player_params_.return_after_s.size()];
      if (!ball_in_cup_ && in_state >= hold) {
        ball_in_cup_ = true;
        ++returned_;
      }
      break;
    }
    case game::State::kAvoid:
      break;
  }
}

}  // namespace robogame::app
