#pragma once
// The odometry the tracker needs, from the scans where no odometry is given: each scan's motion from the
// ScanMatcher integrated into the laser's pose, handed to PersonTracker::process as the base's pose; the
// tracker's leg candidates and people of each scan are left out of the next match (they move). One object
// per recording or robot; no allocation.

#include <array>
#include <cstdint>

#include "firmware/perception/scan_matcher.hpp"
#include "firmware/perception/tracker.hpp"

namespace robogame::perception {

class EgoMotion {
 public:
  // `laser_mount` is the laser's pose on the base (Params::laser_mount), so that the pose handed out is
  // the base's, as the tracker expects.
  explicit EgoMotion(const ScanMatcherParams& params = {}, const core::Pose2& laser_mount = {})
      : matcher_(params), mount_(laser_mount) {}

  // The base's pose at `scan`, from the motion matched since the previous scan (the first scan's laser
  // pose is the origin).
  core::Pose2 advance(const core::LaserScan& scan) {
    latest_ = matcher_.match(scan);
    ++counts_[static_cast<std::size_t>(latest_.status)];
    laser_ = laser_.compose(latest_.motion);
    return laser_.compose(mount_.inverse());
  }

  // After `tracker` processed the scan given to advance(): its leg candidates (laser frame) and its
  // people are not matched against in the next scan.
  void exclude_tracked(const PersonTracker& tracker) {
    std::size_t n = 0;
    for (const LegCandidate& leg : tracker.legs()) {
      if (n < places_.size()) {
        places_[n++] = leg.position;
      }
    }
    for (const PersonEstimate& person : tracker.people()) {
      if (n < places_.size()) {
        places_[n++] = tracker.laser_pose().inverse_transform(person.position);
      }
    }
    matcher_.exclude(std::span<const core::Vec2>(places_.data(), n));
  }

  const MotionEstimate& latest() const { return latest_; }
  // Scans by the status of their estimate.
  std::uint64_t count(MatchStatus status) const { return counts_[static_cast<std::size_t>(status)]; }
  const core::Pose2& laser_pose() const { return laser_; }

 private:
  ScanMatcher matcher_;
  core::Pose2 mount_;
  core::Pose2 laser_;
  MotionEstimate latest_;
  std::array<std::uint64_t, 4> counts_{};
  std::array<core::Vec2, kMaxLegs + kMaxTracks> places_{};
};

}  // namespace robogame::perception
