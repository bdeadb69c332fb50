#include "app/robogame-rig/rig/envelope_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace robogame::rig {

unsigned EnvelopeMonitor::check(const EnvelopeSample& s) {
  unsigned broke = 0;
  ++counters_.samples;
  const core::Vec2 v = core::rotate(s.body_twist.linear(), s.robot.heading);
  const double speed = v.norm();
  counters_.max_speed = std::max(counters_.max_speed, speed);
  if (speed > params_.max_speed_mps * (1.0 + params_.speed_tolerance)) {
    if (counters_.speed_violations++ == 0) {
      counters_.first_speed = {s.t_s, speed, 0.0};
    }
    broke |= 1U;
  }

  if (have_previous_ && s.t_s > previous_t_) {
    const double dt = s.t_s - previous_t_;
    const double rate = (speed - previous_v_.norm()) / dt;  // > 0 speeding up
    if (rate > 0.0) {
      counters_.max_accel = std::max(counters_.max_accel, rate);
      if (rate > params_.max_accel_mps2 * (1.0 + params_.accel_tolerance)) {
        if (counters_.accel_violations++ == 0) {
          counters_.first_accel = {s.t_s, rate, speed};
        }
        broke |= 2U;
      }
    } else {
      counters_.max_brake = std::max(counters_.max_brake, -rate);
    }
  }
  have_previous_ = true;
  previous_t_ = s.t_s;
  previous_v_ = v;

  const core::Vec2 to_person = s.person - s.robot.position;
  const double d = to_person.norm();
  if (d > 1e-9) {
    const double approach = v.dot(to_person / d);
    if (approach > params_.approach_speed_mps) {
      counters_.min_moving_distance = std::min(counters_.min_moving_distance, d);
      if (d < params_.min_person_distance_m - params_.distance_tolerance_m) {
        if (counters_.person_violations++ == 0) {
          counters_.first_person = {s.t_s, d, approach};
        }
        broke |= 4U;
      }
    }
  }
  return broke;
}

}  // namespace robogame::rig
