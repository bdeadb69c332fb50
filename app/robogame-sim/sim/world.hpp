#pragma once
// The simulated world of one run: the room, the robot base, its laser, one person with a player model, and
// the cup with the ball. step() advances it by one control tick with the robot's commanded velocity; the
// world then offers what the robot's devices would deliver (a scan every laser period, odometry, the cup
// switch) as controller Inputs.
//
// The ball: while it sits in the cup, the robot offers it (faces the person and does not turn away) and the
// person reaches for it within reach of the robot for hand_over_dwell_s, the person takes it (the cup
// switch opens); while the person holds it and reaches for the cup within reach for the same time, it is
// back in the cup (the switch closes). When the robot gives a game up (it lost the player), the session
// tells the world (robot_ended_game) and the player puts the ball back: that return ends no game.

#include <cstdint>
#include <vector>

#include "app/robogame-sim/sim/bystander.hpp"
#include "app/robogame-sim/sim/person_body.hpp"
#include "app/robogame-sim/sim/player.hpp"
#include "app/robogame-sim/sim/robot_plant.hpp"
#include "app/robogame-sim/sim/scene.hpp"
#include "app/robogame-sim/world/laser_model.hpp"
#include "firmware/controller/inputs.hpp"
#include "firmware/core/laser_scan.hpp"

namespace robogame::sim {

struct WorldParams {
  double tick_s = 0.02;  // the controller's loop period (50 Hz)
  double hand_over_dwell_s = 0.4;
  // The robot offers the ball (paper: it invites by approaching the player from the front and waiting):
  // only while the person is within offer_bearing_rad of the robot's front, the robot turns slower than
  // offer_max_turn_rate and moves slower than offer_max_speed can the ball be taken. A roaming robot that
  // drives past or turns away from someone in its path does not offer it (the controller would not start
  // a game then).
  double offer_bearing_rad = 0.6;
  double offer_max_turn_rate = 0.5;  // rad/s
  double offer_max_speed = 0.2;      // m/s
  // How far beyond its body the player keeps from walls and furniture where it chooses to stand (a body
  // pressed against a wall hides its legs from the leg detector, and people do not stand like that).
  double wall_margin_m = 0.25;
  // The player's body stops this far from the robot's rim (body to rim; their hand reaches over it), and
  // coming to take or give the ball at arm's length: their centre player_cup_share of their reach beyond
  // the rim (the cup within reach, the bodies apart), whichever is farther.
  double player_robot_gap_m = 0.05;
  double player_cup_share = 0.8;
  double evaluation_period_s = 20.0;  // told to the player model (its scripted skill part counts periods)
  double avoid_s = 3.0;
  RobotPlantParams robot;
  LaserParams laser;
  PersonBodyParams person;
};

struct WorldEvents {
  bool ball_taken = false;     // on this tick
  bool ball_returned = false;  // on this tick (a hand-back or a put-back)
  bool put_back = false;       // the return was a put-back after the robot gave the game up
  bool new_scan = false;
};

class World {
 public:
  World(const Scene& scene, const WorldParams& params, const SkillParts& parts, std::uint64_t seed);

  // Advances the world by one tick with the robot's command. Returns what happened on this tick; never fails.
  WorldEvents step(const core::Twist2& command);

  // The devices' view of this tick, as the robot's loop would hand it to Controller::step. The scan pointer
  // refers to this world's buffer and is set only on ticks with a new scan. Returns it; never fails.
  controller::Inputs inputs() const;

  double time_s() const { return static_cast<double>(ticks_) * params_.tick_s; }
  core::TimePoint now() const;
  std::uint64_t ticks() const { return ticks_; }
  bool ball_in_cup() const { return ball_in_cup_; }
  const Scene& scene() const { return scene_; }
  const RobotPlant& robot() const { return robot_; }
  const PersonBody& person() const { return person_; }
  PlayerModel& player() { return player_; }
  const PlayerModel& player() const { return player_; }
  const LaserModel& laser() const { return laser_; }
  const core::LaserScan& last_scan() const { return scan_; }
  const WorldParams& params() const { return params_; }
  // The person's pose relative to the robot (robot frame, heading relative to the robot's): the truth that
  // the case base's features estimate.
  core::Pose2 person_in_robot_frame() const;
  double person_distance() const;
  // Segments and circles as the laser sees them now (the scene plus the person's legs).
  void obstacles(std::vector<Circle>& circles) const;
  // Puts the ball in the cup or in the person's hands (experiments starting mid-game). Never fails.
  void set_ball_in_cup(bool in_cup) { ball_in_cup_ = in_cup; }
  // The robot gave the game up while the person holds the ball: the person goes to put it back, and that
  // return is reported as a put-back. Does nothing while the ball is in the cup. Never fails.
  void robot_ended_game();
  // Whether the robot offers the ball to the person now (see WorldParams::offer_bearing_rad).
  bool robot_offers_ball() const;
  void place(const core::Pose2& robot, const core::Pose2& person);
  // Other people in the room, who do not play (bystanders): they walk, the laser sees them and the robot
  // bumps into them. The player's body can change places with one of them (people taking turns: the
  // player model then plays with that body and the former player walks as a bystander). Never fail.
  void add_bystander(const Bystander& b) { bystanders_.push_back(b); }
  const std::vector<Bystander>& bystanders() const { return bystanders_; }
  void swap_player_with_bystander(std::size_t i);

 private:
  Scene scene_;
  WorldParams params_;
  RobotPlant robot_;
  LaserModel laser_;
  PersonBody person_;
  PlayerModel player_;
  core::LaserScan scan_;
  std::vector<Circle> circles_;
  std::vector<Bystander> bystanders_;
  std::vector<Circle> people_discs_;  // scratch for the bystanders' step
  std::uint64_t ticks_ = 0;
  std::uint64_t ticks_per_scan_ = 5;
  bool scan_this_tick_ = false;
  core::TimePoint scan_stamp_{};
  bool ball_in_cup_ = true;
  double reach_time_ = 0.0;
  bool game_given_up_ = false;
};

}  // namespace robogame::sim
