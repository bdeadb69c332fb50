#pragma once
// What the core is told on every tick. Every input carries the time it was measured, so the core itself
// decides what is stale (DESIGN rule: every input can be missing or stale).

#include "firmware/cbr/case.hpp"
#include "firmware/core/device_status.hpp"
#include "firmware/core/laser_scan.hpp"
#include "firmware/core/pose2.hpp"
#include "firmware/core/time.hpp"
#include "firmware/perception/person.hpp"

namespace robogame::controller {

using DeviceStatus = core::DeviceStatus;

struct Inputs {
  core::TimePoint now{};

  // A scan that arrived since the previous tick, or nullptr. Owned by the caller for the tick's duration.
  // step() runs the person tracker on it (unless `person` below is given) and takes its obstacles, both
  // with the odometry pose at the scan's stamp (interpolated from the odometry of earlier ticks).
  const core::LaserScan* new_scan = nullptr;
  DeviceStatus laser;

  // Wheel odometry: the base's pose in the odometry frame, as of drives.stamp (the time of the drive
  // feedback it was integrated to).
  core::Pose2 odometry;
  DeviceStatus drives;

  // The cup switch after debouncing: true while the ball sits in the cup.
  bool ball_in_cup = false;
  DeviceStatus cup;

  // Set by the loop when the previous tick overran its deadline.
  bool loop_overrun = false;

  // The player id set by the operator (0 = unknown): cases are learnt per player.
  cbr::PlayerId player_id = 0;

  // The operator holds the robot (paused or stopped it). While set the command is zero (kStopHeld), the
  // game waits with its clock stopped and the face shows it; on release the command ramps up from zero.
  bool operator_hold = false;

  // The player from outside the core, or nullptr. When given, it replaces the tracker's player (the
  // tracker is then not run): for the simulator's ground truth and for tests. Odometry frame; a track_id
  // of 0 or a stamp older than ControllerParams::person_timeout means "no person".
  const perception::PersonEstimate* person = nullptr;
};

}  // namespace robogame::controller
