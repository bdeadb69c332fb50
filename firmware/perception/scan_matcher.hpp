#pragma once
// The laser's rigid motion between the previous scan and this one, from the scans alone (ego-motion where
// no odometry is given): point-to-line ICP with projective (beam index) correspondences against the
// previous scan, a Huber weight and a shrinking gate against what moved, the returns around legs and
// people left out, and the motion predicted from the latest velocity as a prior, which alone decides the
// directions the scan leaves open (a corridor's length). Every estimate says how good it is; a poor match
// gives the prediction, decaying towards "no motion", never an invented motion. All storage is inside the
// object (about 50 kB); match() allocates nothing and reads no clock (time is the scan's stamp).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware/core/beam_trig.hpp"
#include "firmware/core/laser_scan.hpp"
#include "firmware/core/pose2.hpp"
#include "firmware/core/time.hpp"
#include "firmware/perception/params.hpp"

namespace robogame::perception {

enum class MatchStatus : std::uint8_t {
  kNoReference,  // the first scan, after a gap or a scan of bad geometry: no motion known (zero)
  kMatched,      // every direction constrained by the scan
  kDegenerate,   // matched, but the weakest direction was left to the prior (MotionEstimate::constraint)
  kPredicted,    // the match was poor or implausible: the (decaying) constant-velocity prediction
};

const char* to_string(MatchStatus status);

struct MotionEstimate {
  MatchStatus status = MatchStatus::kNoReference;
  core::Pose2 motion;  // this scan's laser frame in the previous scan's laser frame
  int points = 0;      // returns of this scan that were matched (every beam_stride-th valid one)
  int inliers = 0;     // of them paired within the final gate
  double inlier_share = 0.0;
  double rms_residual = 0.0;  // m, point-to-line over the inliers
  double constraint = 0.0;    // the weakest direction's information per inlier (0-1)
  int iterations = 0;
};

class ScanMatcher {
 public:
  explicit ScanMatcher(const ScanMatcherParams& params = {});

  // Replaces the parameters and forgets the reference scan and the velocity.
  void reset(const ScanMatcherParams& params);
  void reset() { reset(params_); }

  // The motion of the laser from the previous scan given to `scan`. The reference matched against is a
  // keyframe: an earlier scan kept until the laser has moved keyframe_distance or turned keyframe_angle
  // from it (or a match fails), so that a laser standing still or creeping does not add up the noise of
  // every scan. A scan of bad geometry or a stamp not after the previous one gives kNoReference and
  // clears the reference.
  MotionEstimate match(const core::LaserScan& scan);

  // Leaves the reference's returns within exclusion_radius of `places` (the laser frame of the latest scan
  // given to match(): its legs and people) out of the next matches. Call between match() calls.
  void exclude(std::span<const core::Vec2> places);

  const ScanMatcherParams& params() const { return params_; }

 private:
  struct ReferenceBeam {
    core::Vec2 point;
    core::Vec2 normal;
    bool usable = false;  // a return with a line through it, not excluded
  };

  void set_reference(const core::LaserScan& scan);
  core::Pose2 prediction(double dt) const;
  MotionEstimate predicted(MotionEstimate e, double dt);

  ScanMatcherParams params_;
  core::BeamTrigTable trig_;
  std::array<ReferenceBeam, core::kMaxBeams> reference_{};
  std::array<core::Vec2, core::kMaxBeams> scan_points_{};  // this scan's returns (scratch)
  std::array<double, core::kMaxBeams> scan_ranges_{};
  std::array<bool, core::kMaxBeams> scan_valid_{};
  bool have_reference_ = false;
  core::TimePoint latest_stamp_{};  // of the latest scan matched
  core::Pose2 key_to_latest_;       // the latest scan's laser pose in the reference's frame
  double reference_angle_min_ = 0.0;
  double reference_increment_ = 0.0;
  std::size_t reference_count_ = 0;
  // The latest velocity of the laser in its own frame (m/s, rad/s) behind the prediction.
  double velocity_x_ = 0.0;
  double velocity_y_ = 0.0;
  double velocity_turn_ = 0.0;
};

}  // namespace robogame::perception
