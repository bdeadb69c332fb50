#pragma once
// The rig's own check of the safety envelope, independent of the controller: from the robot's body
// velocity as its drives measure it and the true poses of robot and person in the simulated world, every
// tick. Counts ticks that break a limit; the first of each kind is kept for the log.
//
//  - speed: |v| above max_speed * (1 + speed_tolerance);
//  - acceleration: speeding up (|v| growing) faster than max_accel * (1 + accel_tolerance). Braking harder
//    is allowed: a fault stop ramps the drives down on their quick-stop deceleration by design;
//  - person: the robot moving towards the person faster than approach_speed while the centres are closer
//    than min_person_distance - distance_tolerance (the person walking up to a standing robot is not the
//    robot's doing).

#include <cstdint>

#include "app/robogame-rig/rig/rig_config.hpp"
#include "firmware/core/pose2.hpp"

namespace robogame::rig {

struct EnvelopeSample {
  double t_s = 0.0;         // time of the sample
  core::Twist2 body_twist;  // measured by the drives, robot frame
  core::Pose2 robot;        // true pose, world frame
  core::Vec2 person;        // true centre of the person, world frame
};

struct EnvelopeViolation {
  double t_s = 0.0;
  double value = 0.0;  // the measured speed, acceleration or distance
  double other = 0.0;  // acceleration: the speed; person: the approach speed
};

struct EnvelopeCounters {
  std::uint64_t samples = 0;
  std::uint64_t speed_violations = 0;
  std::uint64_t accel_violations = 0;
  std::uint64_t person_violations = 0;
  double max_speed = 0.0;
  double max_accel = 0.0;            // largest speeding-up rate seen
  double max_brake = 0.0;            // largest slowing-down rate seen (not a violation)
  double min_moving_distance = 1e9;  // smallest centre distance while approaching the person
  EnvelopeViolation first_speed, first_accel, first_person;
};

class EnvelopeMonitor {
 public:
  explicit EnvelopeMonitor(const EnvelopeParams& params) : params_(params) {}

  // Checks one sample against the envelope (the first sample only sets the reference for acceleration).
  // Returns a bit set of what this sample broke (1 speed, 2 acceleration, 4 person); never fails.
  unsigned check(const EnvelopeSample& s);

  const EnvelopeCounters& counters() const { return counters_; }
  std::uint64_t violations() const {
    return counters_.speed_violations + counters_.accel_violations + counters_.person_violations;
  }

 private:
  EnvelopeParams params_;
  EnvelopeCounters counters_;
  bool have_previous_ = false;
  double previous_t_ = 0.0;
  core::Vec2 previous_v_;  // world frame
};

}  // namespace robogame::rig
