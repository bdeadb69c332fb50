#pragma once

#include <array>
#include <memory>
#include <span>

#include "firmware/cbr/case_base.hpp"
#include "firmware/controller/inputs.hpp"
#include "firmware/controller/odometry_history.hpp"
#include "firmware/controller/outputs.hpp"
#include "firmware/core/beam_trig.hpp"
#include "firmware/core/fixed_vector.hpp"
#include "firmware/core/time.hpp"
#include "firmware/face/face.hpp"
#include "firmware/field/potential_field.hpp"
#include "firmware/game/game.hpp"
#include "firmware/motion/envelope.hpp"
#include "firmware/motion/kinematics.hpp"
#include "firmware/motion/limits.hpp"
#include "firmware/motion/roam.hpp"
#include "firmware/motion/stall.hpp"
#include "firmware/perception/params.hpp"

namespace robogame::perception {
class PersonTracker;
}

namespace robogame::controller {

struct ControllerParams {
  core::Duration laser_timeout = core::from_seconds(0.3);
  core::Duration drives_timeout = core::from_seconds(0.1);
  core::Duration cup_timeout = core::from_seconds(1.0);
  // A person estimate not updated by a scan for this long counts as no person (the game's own lost
  // timeout then decides when the game ends).
  core::Duration person_timeout = core::from_seconds(1.0);
  // The loop's nominal period. The acceleration limit allows at most max_accel * min(elapsed, tick_period)
  // per tick: a late tick does not catch up the time it lost, so its setpoint, followed soon by the next
  // on-time one, cannot step the drives faster than the limit per second of real time.
  core::Duration tick_period = core::from_seconds(0.02);
  // A person the game should not play with now (the operator named another player while they were the
  // player, or they did not take the ball the robot offered) is passed over for this long: the controller
  // chooses the nearest other tracked person instead.
  core::Duration pass_over = core::from_seconds(60.0);

  motion::OmniModel model;  // Robotino 3 by default; motion::robotino2() for the older base
  motion::MotionLimits limits;
  motion::EnvelopeParams envelope;
  motion::RoamParams roam;
  field::FieldParams field;
  game::GameParams game;
  cbr::CbrParams cbr;             // used when the controller owns its case base
  perception::Params perception;  // includes the laser's mount pose, also used for obstacles
  face::FaceTable face;           // the head's expressions (app/face loads the file); empty = dark
};

// How the poses of the scans were found in the odometry history, over the controller's life.
struct ScanPoseCounters {
  std::uint64_t interpolated = 0;  // between two odometry samples: the normal case
  std::uint64_t newest = 0;        // at or after the newest sample: that pose
  std::uint64_t oldest = 0;        // older than the whole history: its oldest pose
  std::uint64_t no_history = 0;    // no odometry sample yet: the tick's odometry
};

// One tick of the whole pipeline. Pure: no I/O, no allocation after construction, no clock of its own.
class Controller {
 public:
  // Owns a case base of the default capacity (cbr::kDefaultCaseCapacity), allocated here, at start-up.
  explicit Controller(const ControllerParams& params);
  // Uses the caller's case base (any capacity; it must outlive the controller).
  Controller(const ControllerParams& params, cbr::CaseBase& cases);
  ~Controller();
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  // Computes this tick's outputs from the inputs. Never fails: any stale input or fault yields zero
  // velocity with the reasons set in out.stop_reasons; the game keeps its timers running meanwhile. The
  // operator's hold (in.operator_hold) stops the robot the same way (kStopHeld) and stops the game's
  // clock as well.
  void step(const Inputs& in, Outputs& out);

  // The case base, to read. Its changes leave the core only through Outputs::case_changes (and
  // export_remaining_case_changes at the end), so that nothing outside drains it behind the tick's back.
  const cbr::CaseBase& case_base() const { return *cases_; }
  // Start-up, before the first step: one persisted case into the case base (cbr::CaseBase::load: not
  // marked changed). Returns kOk or why it was refused.
  cbr::LoadStatus load_case(const cbr::Case& c) { return cases_->load(c); }
  // The end of a run (the service stops, a simulated session ends), not for the tick: exports the next of
  // the changes no tick has handed out (cases made in a period cut short, the rest of a carry-over) into
  // the buffer Outputs::case_changes points to, which it overwrites. Call until it returns an empty span.
  std::span<const cbr::CaseChange> export_remaining_case_changes();
  const game::Game& game() const { return game_; }
  game::Game& game() { return game_; }
  const perception::PersonTracker& tracker() const { return *tracker_; }
  perception::PersonTracker& tracker() { return *tracker_; }
  const ControllerParams& params() const { return params_; }
  // The obstacle points the envelope used on the last tick, in that tick's robot frame.
  std::span<const core::Vec2> obstacles() const { return obstacles_robot_.span(); }
  // Where people no longer measured can be, out of the laser's view, as of the last tick (robot frame).
  std::span<const core::Vec2> unseen_people() const { return unseen_robot_.span(); }
  const motion::PersonMemory& person_memory() const { return person_memory_; }
  const ScanPoseCounters& scan_pose_counters() const { return scan_pose_counters_; }

  // Odometry samples kept for pairing scans with the pose at their stamp: 1.28 s of 50 Hz ticks, well
  // beyond the laser's 60-80 ms delivery lag and its staleness timeout.
  static constexpr std::size_t kOdometryHistoryCapacity = 64;
  // The most case changes one tick hands out (Outputs::case_changes). A period's end changes every case
  // visited in it (at most one new case per tick of Evaluate, and the one it evicted): more than this is
  // rare, and the rest then follows on the next ticks.
  static constexpr std::size_t kCaseChangesPerTick = 256;

 private:
  std::uint32_t stale_reasons(const Inputs& in) const;
  core::Pose2 pose_at_scan(const core::LaserScan& scan, const core::Pose2& fallback);
  const perception::PersonEstimate* current_person(const Inputs& in, const core::Pose2& scan_pose);
  void update_obstacles(const Inputs& in, const perception::PersonEstimate* person,
                        const core::Pose2& scan_pose);
  void move_obstacles_to(const core::Pose2& odometry);
  // A base commanded to move whose odometry stays put pushes against something the laser has not seen
  // (motion::StallDetector): where it felt it joins the blind memory, so that the envelope stops the
  // motion into it as for a remembered wall.
  void feel_stall(const Inputs& in, bool drives_fresh, double dt);
  // The game's player among the tracked people: the tracker's unless passed over, else the nearest other
  // within the tracker's acquire range (made the tracker's player). Returns it or nullptr.
  const perception::PersonEstimate* choose_player(core::TimePoint now);
  void pass_over(const perception::PersonEstimate& person, core::TimePoint now);
  bool passed_over(const perception::PersonEstimate& person) const;
  // Everyone tracked but the player, fresh, moved to now, in this tick's robot frame (for the envelope).
  void collect_others(const Inputs& in, const perception::PersonEstimate* player);
  // Remembers every tracked person's latest measurement and collects, in this tick's robot frame, where
  // those no longer measured can be out of the laser's view (for the envelope).
  void collect_unseen(const Inputs& in);
  // This tick's share of the case base's changes: after a period ended (they are the period's result)
  // and on the ticks after it until none is left pending.
  std::span<const cbr::CaseChange> hand_out_case_changes();

  ControllerParams params_;
  std::unique_ptr<cbr::DefaultCaseBase> owned_cases_;
  cbr::CaseBase* cases_;
  std::unique_ptr<perception::PersonTracker> tracker_;
  game::Game game_;

  // The ticks' odometry by the drives' stamps; a scan is paired with the pose at its own stamp.
  OdometryHistory<kOdometryHistoryCapacity> odometry_history_;
  ScanPoseCounters scan_pose_counters_;

  // Obstacle points of the latest scan in the robot frame at that scan (with the odometry pose at the
  // scan's stamp), and the same moved into the robot frame of the current tick by one rigid transform.
  core::BeamTrigTable obstacle_trig_;
  core::FixedVector<core::Vec2, core::kMaxBeams> obstacles_scan_;
  core::Pose2 obstacles_scan_odometry_;
  // Points of earlier scans now behind the robot, appended to obstacles_robot_ for the envelope.
  motion::BlindMemory blind_memory_;
  core::FixedVector<core::Vec2, core::kMaxBeams + motion::BlindMemory::kCapacity> obstacles_robot_;
  // A person passed over, by track and by where that track was last seen: a track that is lost and found
  // again under a new id near that place is still the same person.
  struct PassedOver {
    std::uint32_t track_id = 0;
    core::TimePoint until{};
    core::Vec2 last_seen{};
  };
  core::FixedVector<PassedOver, 8> passed_over_;
  cbr::PlayerId last_player_id_ = 0;
  core::FixedVector<core::Vec2, perception::kMaxTracks> others_robot_;
  motion::PersonMemory person_memory_;
  core::FixedVector<motion::PersonSighting, perception::kMaxTracks> sightings_;
  core::FixedVector<core::Vec2, motion::PersonMemory::kMaxCandidates> unseen_robot_;
  core::Twist2 previous_command_;
  bool motion_refused_ = false;  // the envelope refused the game's wanted motion on the previous tick
  motion::StallDetector stall_;  // the base pushing against something unseen
  core::TimePoint last_now_{};
  bool started_ = false;
  std::uint64_t envelope_overrides_ = 0;
  face::Face face_{params_.face};  // after params_: reads its table
  // Outputs::case_changes points here; owned by the core so that the tick allocates nothing.
  std::array<cbr::CaseChange, kCaseChangesPerTick> case_changes_{};
  std::uint64_t periods_handed_out_ = 0;  // periods ended (won or lost) whose changes went out
  bool case_changes_carried_ = false;     // the last hand-out left changes pending: more on the next tick
};

}  // namespace robogame::controller
