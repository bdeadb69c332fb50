#pragma once
// Multi-person tracker on leg detections: one constant-velocity Kalman filter per person in the odometry
// frame, legs assigned to tracks by a one-to-one minimum-cost assignment (each track has two leg slots),
// tracks confirmed only after several scans and real motion, clutter suppressed by a short-term model of
// static returns, and a player-selection policy. All storage is inside the object (about 300 kB): create it
// once at start-up (static or member storage); process() never allocates.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware/core/fixed_vector.hpp"
#include "firmware/core/laser_scan.hpp"
#include "firmware/core/pose2.hpp"
#include "firmware/core/time.hpp"
#include "firmware/perception/assignment.hpp"
#include "firmware/perception/kalman.hpp"
#include "firmware/perception/leg_detector.hpp"
#include "firmware/perception/leg_pair.hpp"
#include "firmware/perception/params.hpp"
#include "firmware/perception/person.hpp"
#include "firmware/perception/recent_path.hpp"
#include "firmware/perception/static_map.hpp"

namespace robogame::perception {

enum class ScanStatus : std::uint8_t {
  kOk,
  kBadGeometry,       // no beams, too many beams, or a bad angle increment: scan ignored
  kTimeNotIncreasing  // stamp not after the previous scan's: scan ignored
};

// Counted instead of logged (hot path). Monotonic over the tracker's life.
struct TrackerCounters {
  std::uint64_t scans = 0;             // processed
  std::uint64_t rejected_scans = 0;    // bad geometry or time
  std::uint64_t segments_dropped = 0;  // did not fit kMaxSegments
  std::uint64_t legs_dropped = 0;      // did not fit kMaxLegs
  std::uint64_t births = 0;
  std::uint64_t births_dropped = 0;  // no free track slot
  std::uint64_t confirmations = 0;
  std::uint64_t deletions = 0;
  std::uint64_t reacquisitions = 0;  // tentative tracks confirmed with a lately dropped track's id
  std::uint64_t resets = 0;          // all tracks dropped after a gap between scans
  std::uint64_t static_legs = 0;     // leg candidates on static returns
};

class PersonTracker {
 public:
  explicit PersonTracker(const Params& params = {});

  // Replaces the parameters and forgets every track and the static map.
  void reset(const Params& params);
  void reset() { reset(params_); }

  // Processes one scan taken while the robot base was at `odometry` (odometry frame). Returns kOk, or why
  // the scan was ignored (the tracker is then unchanged apart from counters).
  ScanStatus process(const core::LaserScan& scan, const core::Pose2& odometry);

  // Confirmed people after the latest scan, odometry frame.
  std::span<const PersonEstimate> people() const { return people_.span(); }
  // The player among people(), or nullptr when there is none.
  const PersonEstimate* player() const;
  // Makes the confirmed track `track_id` the player. Returns false when no such confirmed track exists.
  bool select_player(std::uint32_t track_id);
  void clear_player() { player_id_ = 0; }
  // `person` moved to `now` by the tracker's motion model, the tracker itself unchanged: for one of
  // people() (same track id and stamp) its track's filter is predicted from the latest scan with the
  // track's turn rate; any other estimate (one injected from outside) is predicted from its own stamp by
  // the straight constant-velocity model with its own velocity. Position, velocity, their variances and
  // a heading from motion follow the prediction; a `now` not after the estimate's time changes nothing.
  PersonEstimate predicted_at(const PersonEstimate& person, core::TimePoint now) const;

  // Leg candidates of the latest scan in the laser frame (for tools and tests).
  std::span<const LegCandidate> legs() const { return legs_.span(); }
  // The laser's pose in the odometry frame at the latest scan.
  const core::Pose2& laser_pose() const { return laser_pose_; }
  // Active tracks, tentative and confirmed.
  std::size_t track_count() const;
  const TrackerCounters& counters() const { return counters_; }
  const Params& params() const { return params_; }

 private:
  struct Track {
    bool active = false;
    bool confirmed = false;
    std::uint32_t id = 0;  // given at confirmation; 0 while tentative
    ConstantVelocityKalman filter;
    LegPairModel leg_pair;                 // where the two legs are around the centre
    RecentPath<kMaxConfirmWindow> recent;  // filtered positions of the latest scans with legs
    int hits = 0;
    int static_hits = 0;
    // m between the legs in the latest scan if both were seen in it, else -1 (is_rigid_pair)
    double pair_spacing = -1.0;
    int pair_hits = 0;        // scans in which both legs were assigned
    double confidence = 0.0;  // log-odds that this is a person (TrackerParams, "Evidence")
    int age = 0;
    int misses = 0;
    int legs_seen = 0;
    double heading = 0.0;
    double turn_rate = 0.0;       // rad/s, smoothed
    double velocity_angle = 0.0;  // of the filter's velocity after the previous update
    bool velocity_angle_valid = false;
    bool heading_from_motion = false;
    core::TimePoint stamp{};
    core::TimePoint born{};
    core::Vec2 measured_position;  // the filter's position and velocity after the latest measurement
    core::Vec2 measured_velocity;
    int memory = -1;  // the remembered dropped track this tentative one was born on (memory_), or -1
  };

  // A confirmed track lately dropped (TrackerParams::memory_time).
  struct RememberedTrack {
    bool valid = false;
    bool claimed = false;  // by a tentative track born on it
    std::uint32_t id = 0;
    core::Vec2 position;  // at the last measurement
    core::Vec2 velocity;
    core::TimePoint seen{};  // the last measurement
    double confidence = 0.0;
  };

  void predict_tracks(double dt);
  void associate_and_update(core::TimePoint stamp, double dt);
  void delete_and_confirm();
  void merge_close_tracks();
  void birth_tracks(core::TimePoint stamp);
  void update_static_map();
  void update_player(core::TimePoint stamp);
  void publish();
  int miss_limit(const Track& t) const;
  double body_heading(const Track& t) const;
  void update_turn_rate(Track& t, double dt) const;
  bool leg_is_static(std::size_t leg) const;
  double leg_evidence(std::size_t leg) const;
  // Both legs seen now and in the previous scan (`previous_spacing` >= 0), their spacing hardly changed.
  bool is_rigid_pair(const Track& t, double previous_spacing, double spacing) const;
  bool by_evidence() const;  // confirm_by_evidence, and there is a leg model to give the evidence
  bool travel_confirms(const Track& t) const;
  bool evidence_confirms(const Track& t) const;
  void remember(const Track& t);
  int claim_memory(core::Vec2 position, core::TimePoint stamp);
  void release_memory(Track& t);
  bool memory_confirms(const Track& t) const;

  Params params_;
  BeamTrigTable trig_;
  core::FixedVector<ScanPoint, core::kMaxBeams> points_;
  std::array<core::Vec2, core::kMaxBeams> points_odom_{};
  core::FixedVector<Segment, kMaxSegments> segments_;
  core::FixedVector<LegCandidate, kMaxLegs> legs_;
  std::array<core::Vec2, kMaxLegs> legs_odom_{};
  std::array<bool, kMaxLegs> leg_static_{};
  std::array<int, kMaxLegs> leg_owner_{};  // track index, or -1
  std::array<Track, kMaxTracks> tracks_{};
  std::array<RememberedTrack, kMaxTracks> memory_{};
  AssignmentSolver<2 * kMaxTracks, kMaxLegs + 2 * kMaxTracks> solver_;
  StaticReturnMap static_map_;
  core::FixedVector<PersonEstimate, kMaxTracks> people_;
  TrackerCounters counters_;
  core::Pose2 laser_pose_;
  core::TimePoint last_stamp_{};
  bool have_scan_ = false;
  std::uint32_t next_id_ = 1;
  std::uint32_t player_id_ = 0;
  core::Vec2 player_last_position_;
  core::TimePoint player_lost_at_{};
  bool player_lost_ = false;
};

}  // namespace robogame::perception
