#pragma once
// The latest odometry samples with their stamps, so that a laser scan is paired with the pose the base had
// when the scan was taken rather than with the pose of the tick that delivers it (60-80 ms later on the
// robot: the scan's stamp is the middle of its sweep, and it reaches the loop on a later tick). Fixed
// capacity, no allocation: a ring that drops the oldest sample when full.

#include <cstddef>
#include <cstdint>

#include "firmware/core/angles.hpp"
#include "firmware/core/pose2.hpp"
#include "firmware/core/ring_buffer.hpp"
#include "firmware/core/time.hpp"

namespace robogame::controller {

// How pose_at() found the pose.
enum class PoseLookup : std::uint8_t {
  kInterpolated,  // between two samples (or exactly on one)
  kNewest,        // at or after the newest sample: the newest pose, held
  kOldest,        // before the oldest sample: the oldest pose, held (the history is shorter than the lag)
  kEmpty          // no sample yet: the caller's fallback is returned
};

struct PoseAt {
  core::Pose2 pose;
  PoseLookup lookup = PoseLookup::kEmpty;
};

template <std::size_t N>
class OdometryHistory {
 public:
  static constexpr std::size_t kCapacity = N;

  // Adds the pose measured at `stamp`. A stamp not after the newest sample's is refused (the same sample
  // handed in again by a tick without new drive feedback, or time going backwards). Returns whether it
  // was stored.
  bool add(core::TimePoint stamp, const core::Pose2& pose) {
    if (!samples_.empty() && stamp <= samples_.newest().stamp) {
      return false;
    }
    (void)samples_.push_overwrite({stamp, pose});  // the oldest sample is the one to lose
    return true;
  }

  // The pose at time t: position linear between the two samples around t, heading along the shorter way
  // round. After the newest sample the newest pose is held, not extrapolated (the odometry is the newer
  // input on every tick, so this only happens while the drives report nothing new, and then the robot is
  // stopped); before the oldest sample the oldest pose is held. Empty: `fallback`.
  PoseAt pose_at(core::TimePoint t, const core::Pose2& fallback) const {
    if (samples_.empty()) {
      return {fallback, PoseLookup::kEmpty};
    }
    if (t >= samples_.newest().stamp) {
      return {samples_.newest().pose, PoseLookup::kNewest};
    }
    if (t < samples_.oldest().stamp) {
      return {samples_.oldest().pose, PoseLookup::kOldest};
    }
    // From the newest back: a scan is a few ticks old, so this stops after a few samples.
    std::size_t i = samples_.size() - 1;
    while (samples_[i - 1].stamp > t) {
      --i;
    }
    const Sample& a = samples_[i - 1];
    const Sample& b = samples_[i];
    const double s = core::to_seconds(t - a.stamp) / core::to_seconds(b.stamp - a.stamp);
    const core::Vec2 position = a.pose.position + (b.pose.position - a.pose.position) * s;
    const double heading =
        core::wrap_angle(a.pose.heading + s * core::angle_difference(b.pose.heading, a.pose.heading));
    return {core::Pose2{position, heading}, PoseLookup::kInterpolated};
  }

  std::size_t size() const { return samples_.size(); }
  bool empty() const { return samples_.empty(); }
  // Unchecked: the history must not be empty.
  core::TimePoint oldest_stamp() const { return samples_.oldest().stamp; }
  core::TimePoint newest_stamp() const { return samples_.newest().stamp; }
  void clear() { samples_.clear(); }

 private:
  struct Sample {
    core::TimePoint stamp{};
    core::Pose2 pose;
  };
  core::RingBuffer<Sample, N> samples_;
};

}  // namespace robogame::controller
