#include "app/robogame-sim/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace robogame::sim {
namespace {

// The world's clock starts at 1 s so that no device stamp is zero (zero reads as "never" in places).
constexpr std::int64_t kEpochNs = 1'000'000'000;

}  // namespace

World::World(const Scene& scene, const WorldParams& params, const SkillParts& parts, std::uint64_t seed)
    : scene_(scene),
      params_(params),
      robot_(params.robot, scene.robot_start, seed ^ 0x9E3779B97F4A7C15ULL),
      laser_(params.laser, seed ^ 0xC2B2AE3D27D4EB4FULL),
      person_(params.person, scene.person_start),
      player_(parts, seed ^ 0x165667B19E3779F9ULL) {
  const double ratio = params_.laser.period_s / params_.tick_s;
  ticks_per_scan_ = ratio >= 1.0 ? static_cast<std::uint64_t>(std::llround(ratio)) : 1;
  circles_.reserve(scene_.circles.size() + 2);
}

core::TimePoint World::now() const {
  return core::time_from_ns(kEpochNs + static_cast<std::int64_t>(ticks_) *
                                           static_cast<std::int64_t>(std::llround(params_.tick_s * 1e9)));
}

void World::place(const core::Pose2& robot, const core::Pose2& person) {
  robot_.place(robot);
  person_.place(person);
}

void World::obstacles(std::vector<Circle>& circles) const {
  circles.assign(scene_.circles.begin(), scene_.circles.end());
  for (const Circle& leg : person_.legs()) {
    circles.push_back(leg);
  }
  for (const Bystander& b : bystanders_) {
    for (const Circle& leg : b.body().legs()) {
      circles.push_back(leg);
    }
  }
}

void World::swap_player_with_bystander(std::size_t i) {
  if (i < bystanders_.size()) {
    std::swap(person_, bystanders_[i].body());
  }
}

core::Pose2 World::person_in_robot_frame() const {
  return robot_.pose().relative(person_.pose());
}

double World::person_distance() const {
  return core::distance(robot_.pose().position, person_.pose().position);
}

bool World::robot_offers_ball() const {
  const core::Pose2 rel = person_in_robot_frame();
  const double bearing = std::atan2(rel.position.y, rel.position.x);
  return std::abs(bearing) <= params_.offer_bearing_rad &&
         std::abs(robot_.twist().omega) <= params_.offer_max_turn_rate &&
         robot_.twist().linear().norm() <= params_.offer_max_speed;
}

void World::robot_ended_game() {
  if (ball_in_cup_) {
    return;
  }
  game_given_up_ = true;
  player_.on_game_given_up(time_s());
}

WorldEvents World::step(const core::Twist2& command) {
  WorldEvents ev;
  const double dt = params_.tick_s;
  ++ticks_;
  const double t = time_s();

  PlayerView view;
  view.t = t;
  view.self = person_.pose();
  view.robot = robot_.pose();
  view.robot_radius = params_.robot.radius_m;
  view.holding_ball = !ball_in_cup_;
  view.evaluation_period_s = params_.evaluation_period_s;
  view.avoid_s = params_.avoid_s;
  view.keep_clear_m = params_.person.body_radius_m + params_.wall_margin_m;
  view.robot_offers = ball_in_cup_ && robot_offers_ball();
  view.robot_still = robot_.twist().linear().norm() < 0.05 && std::abs(robot_.twist().omega) < 0.1;
  const PlayerAction action = player_.decide(view, scene_, dt);

  // The base is stopped by the body of the person nearest to it (two people touching it at once: the
  // safety sweep counts the other as a contact).
  Circle nearest = person_.disc();
  for (const Bystander& b : bystanders_) {
    const Circle c = b.body().disc();
    if (core::distance(c.centre, robot_.pose().position) <
        core::distance(nearest.centre, robot_.pose().position)) {
      nearest = c;
    }
  }
  robot_.step(command, dt, scene_, nearest);
  // The player does not walk into the robot they see: they slow down in time and stop at arm's length
  // (their hand reaches the cup beyond the rim; the bodies stay apart).
  const Circle robot_disc{robot_.pose().position, params_.robot.radius_m};
  const double gap = std::max(params_.player_robot_gap_m,
                              params_.player_cup_share * player_.reach() - params_.person.body_radius_m);
  const core::Vec2 v = brake_for(action.velocity, person_.disc(), robot_disc, gap, person_.braking_decel());
  person_.step(v, action.facing, dt, scene_, &robot_disc);
  for (std::size_t i = 0; i < bystanders_.size(); ++i) {
    people_discs_.assign(1, person_.disc());
    for (std::size_t j = 0; j < bystanders_.size(); ++j) {
      if (j != i) {
        people_discs_.push_back(bystanders_[j].body().disc());
      }
    }
    bystanders_[i].step(dt, scene_, robot_disc, people_discs_);
  }

  // The hand-over: reaching within reach for the dwell time moves the ball.
  const bool within = person_distance() <= params_.robot.radius_m + player_.reach();
  if (action.offer_hand && within && (!ball_in_cup_ || robot_offers_ball())) {
    reach_time_ += dt;
  } else {
    reach_time_ = 0.0;
  }
  if (reach_time_ >= params_.hand_over_dwell_s) {
    reach_time_ = 0.0;
    if (ball_in_cup_) {
      ball_in_cup_ = false;
      ev.ball_taken = true;
      player_.on_ball_taken(t);
    } else {
      ball_in_cup_ = true;
      ev.ball_returned = true;
      ev.put_back = game_given_up_;
      game_given_up_ = false;
      player_.on_ball_returned(t);
    }
  }

  scan_this_tick_ = ticks_ % ticks_per_scan_ == 0;
  if (scan_this_tick_) {
    obstacles(circles_);
    laser_.scan(robot_.pose(), scene_.segments, circles_, now(), scan_);
    scan_stamp_ = now();
    ev.new_scan = true;
  }
  return ev;
}

controller::Inputs World::inputs() const {
  controller::Inputs in;
  in.now = now();
  in.new_scan = scan_this_tick_ ? &scan_ : nullptr;
  in.laser = {true, scan_stamp_};
  if (ticks_ < ticks_per_scan_) {
    in.laser.stamp = now();  // no scan yet: the laser has just started
  }
  in.odometry = robot_.odometry();
  in.drives = {true, now()};
  in.ball_in_cup = ball_in_cup_;
  in.cup = {true, now()};
  return in;
}

}  // namespace robogame::sim
