#pragma once
// The base stalling against something the laser has not seen: commanded to move, its odometry stays put
// for a few ticks (on the robot the wheels stall against the obstacle; in the simulator the base refuses
// the move). What stops it lies on the leading half of its rim, and where the laser looks it would have
// been seen, so it is felt on the part of that half beyond the laser's view (the flank the robot leads
// with when it moves sideways), or straight ahead when all of that half is in view. The points go into the
// blind memory, where the envelope stops the motion into them as for a remembered wall.

#include <cstdint>

#include "firmware/core/fixed_vector.hpp"
#include "firmware/core/pose2.hpp"

namespace robogame::motion {

struct StallParams {
  double min_commanded_speed = 0.1;  // m/s: slower commands are not judged
  double moved_share = 0.2;          // moving less than this share of the commanded distance is not moving
  int ticks = 3;                     // in a row (the drives' ramp lags the command by far less)
};

class StallDetector {
 public:
  static constexpr std::size_t kMaxFeltPoints = 13;

  // One tick: `commanded` is the previous tick's command (what the base was told to do since the previous
  // odometry), `odometry` this tick's pose, `drives_fresh` whether the drives delivered a new sample (a
  // stale one is not a stall). Returns true on the tick a stall is found (once per stall).
  bool update(const StallParams& params, const core::Twist2& commanded, const core::Pose2& odometry,
              bool drives_fresh, double dt);

  // Where the stalled base felt the obstacle, odometry frame: points `rim_m` from the centre on the part
  // of the leading half (about the direction of `commanded`) beyond `half_fov_rad`, or the one ahead.
  // Returns false when out was too small for them all.
  static bool felt_points(const core::Twist2& commanded, const core::Pose2& odometry, double half_fov_rad,
                          double rim_m, core::IFixedVector<core::Vec2>& out);

  std::uint64_t stalls() const { return stalls_; }

 private:
  core::Pose2 previous_;
  bool known_ = false;
  int still_ticks_ = 0;
  std::uint64_t stalls_ = 0;
};

}  // namespace robogame::motion
