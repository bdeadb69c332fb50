#pragma once

#include <cstdint>
#include <span>

#include "firmware/cbr/case.hpp"
#include "firmware/core/pose2.hpp"
#include "firmware/face/face.hpp"
#include "firmware/game/game.hpp"
#include "firmware/motion/kinematics.hpp"

namespace robogame::controller {

// Why the commanded velocity was forced to zero on this tick (bit set; 0 = moving freely).
enum StopReason : std::uint32_t {
  kStopNone = 0,
  kStopLaserStale = 1U << 0,
  kStopDrivesStale = 1U << 1,
  kStopCupStale = 1U << 2,
  // 1U << 3 was "device fault", never set: a device's own fault is DeviceStatus::ok = false, a stale reason.
  kStopLoopOverrun = 1U << 4,
  kStopNotStarted = 1U << 5,
  kStopBadInput = 1U << 6,  // odometry or time not usable (non-finite pose, time going backwards)
  kStopHeld = 1U << 7,      // the operator holds the robot (Inputs::operator_hold): the game waits
};

// One sample of what the core is doing, every tick.
struct Telemetry {
  game::State state = game::State::kRoam;
  bool avoid_ends_game = false;  // Avoid after the ball came back (then Roam), else before Evaluate
  float psi = 0.5F;
  float mean_psi = 0.5F;  // over the whole case base
  std::uint32_t game_id = 0;
  std::uint32_t period = 0;
  double period_elapsed_s = 0.0;
  cbr::CaseId case_id = 0;  // the case PSI came from on this tick (Evaluate), 0 otherwise
  std::uint32_t case_count = 0;
  std::uint32_t pending_case_changes = 0;  // in the case base after this tick's hand-out (case_changes)
  bool person_present = false;
  double person_distance_m = 0.0;
  core::Pose2 person;  // as the game was given it: this tick's robot frame, heading relative to the robot's
  std::uint32_t person_track_id = 0;
  // The same person as its estimate gives it: odometry frame, at its latest scan (the stored path).
  core::Vec2 person_odometry;
  bool ball_in_cup = false;  // the level the game accepted (after its own settle time)
  std::uint32_t obstacle_points = 0;
  std::uint32_t shape_flags = 0;  // motion::ShapeFlag | motion::EnvelopeFlag of this tick's command
  core::Twist2 desired;           // what the game asked for, before limits and envelope
  std::uint64_t transitions = 0;
  std::uint64_t envelope_overrides = 0;
  std::uint64_t events_dropped = 0;
};

struct Outputs {
  core::Twist2 command;             // body velocity for the drives, already limited
  motion::WheelSpeeds wheel_rpm{};  // the same command as motor speeds (motors 1..3) of the configured model
  std::uint32_t stop_reasons = kStopNone;
  Telemetry telemetry;
  // This tick's game events, in order (state changes, game and period results, case-base notices), for
  // the log and the storage queue.
  game::EventList events;
  // The case base's changes handed out on this tick (upserts and removals, cbr::CaseBase::export_changes
  // order), for the store: on the tick a period ends they are that period's result; when there were more
  // than Controller::kCaseChangesPerTick the rest follows on the next ticks (pending_case_changes > 0), so
  // none is lost. Points into the controller; valid until its next step. Empty on most ticks.
  std::span<const cbr::CaseChange> case_changes;
  // The head's expression and frame for this tick (docs/head.md).
  face::FaceOutput face;
};

}  // namespace robogame::controller
