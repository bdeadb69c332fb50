#pragma once
// The simulated Robotino base: an omni-drive body that follows the commanded body velocity through the
// drives' acceleration ramps and speed limit, stops at walls, obstacles and the person (a bump is
// counted), and reports wheel odometry with noise (slip and scale error on the measured velocity,
// integrated like the real odometry, so it drifts from the truth).

#include <cstdint>

#include "app/robogame-sim/world/random.hpp"
#include "app/robogame-sim/world/scene.hpp"
#include "firmware/core/pose2.hpp"

namespace robogame::sim {

struct RobotPlantParams {
  double radius_m = 0.23;            // Robotino 3 is about 0.45 m across
  double max_linear_speed = 0.8;     // m/s, what the drives can do (the controller limits itself lower)
  double max_angular_speed = 2.5;    // rad/s
  double linear_accel = 1.5;         // m/s^2, the drives' ramp
  double angular_accel = 5.0;        // rad/s^2
  double odom_linear_sigma = 0.02;   // fraction of the speed, white noise per tick on the measured velocity
  double odom_angular_sigma = 0.03;  // fraction of the rotation rate
  double odom_scale_error = 0.01;    // a fixed wheel-radius error, drawn once per run in [-e, e]
};

struct RobotPlantCounters {
  std::uint64_t bumps = 0;  // ticks on which a move was refused because it would hit something
};

class RobotPlant {
 public:
  RobotPlant(const RobotPlantParams& params, const core::Pose2& start, std::uint64_t seed);

  // Moves the robot for dt seconds towards the commanded body velocity. A move into a wall, an obstacle or
  // the disc `person_disc` (centre, radius; radius <= 0 for none) that brings it nearer is refused and the
  // velocity zeroed (a robot in contact may move away). Returns true when the robot moved freely; never
  // fails.
  bool step(const core::Twist2& command, double dt, const Scene& scene, const Circle& person_disc);

  const core::Pose2& pose() const { return pose_; }          // truth, world frame
  const core::Twist2& twist() const { return twist_; }       // truth, body frame
  const core::Pose2& odometry() const { return odometry_; }  // what the wheels report, odometry frame
  const core::Twist2& measured_twist() const { return measured_; }
  const RobotPlantParams& params() const { return params_; }
  const RobotPlantCounters& counters() const { return counters_; }
  // Puts the robot somewhere (experiments that start a game from a set pose); odometry is kept continuous.
  void place(const core::Pose2& pose);

 private:
  RobotPlantParams params_;
  Rng rng_;
  double scale_ = 1.0;
  core::Pose2 pose_;
  core::Twist2 twist_;
  core::Pose2 odometry_;
  core::Twist2 measured_;
  RobotPlantCounters counters_;
};

}  // namespace robogame::sim
