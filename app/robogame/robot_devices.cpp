#include "app/robogame/robot_devices.hpp"

#include <spdlog/spdlog.h>

namespace robogame::app {

namespace {

DriveDeviceParams drive_params(const RobotDevicesParams& p) {
  return DriveDeviceParams{p.can, p.drives, p.model, p.stop_ramp};
}

}  // namespace

RobotDevices::RobotDevices(const RobotDevicesParams& params)
    : params_(params),
      drives_(drive_params(params)),
      cup_(params.cup),
      laser_(params.laser),
      head_(params.head),
      head_backoff_(params.reopen_min, params.reopen_max),
      supervisor_(SupervisorParams{params.reopen_min, params.reopen_max}) {
  // The order of the indices kDrives, kCup, kLaser.
  (void)supervisor_.add(drives_);
  (void)supervisor_.add(cup_);
  (void)supervisor_.add(laser_);
}

bool RobotDevices::open(core::TimePoint now) {
  const bool all = supervisor_.start(now);
  // The head: a missing one is a warning, the robot plays with a dark face.
  if (params_.head.enabled && !head_.open()) {
    head_open_failed(now);
  }
  return all;
}

void RobotDevices::read(core::TimePoint now, controller::Inputs& in) {
  supervisor_.read(now, in);
}

void RobotDevices::write(core::TimePoint now, const controller::Outputs& out) {
  write_head(now, out.face);
  supervisor_.write(now, out);
}

void RobotDevices::head_open_failed(core::TimePoint now) {
  // Said once until the head is back: a head left unplugged must not fill the journal.
  if (!head_failure_logged_) {
    spdlog::warn(
        "{} (check [head] device = \"{}\", address); the face stays dark, the robot plays on; "
        "retrying with back-off",
        head_.error(), params_.head.device);
    head_failure_logged_ = true;
  }
  head_backoff_.failed(now);
}

void RobotDevices::write_head(core::TimePoint now, const face::FaceOutput& face) {
  if (!params_.head.enabled) {
    return;
  }
  if (!head_.is_open()) {
    if (!head_backoff_.due(now)) {
      return;
    }
    if (!head_.open()) {
      head_open_failed(now);
      return;
    }
    if (head_failure_logged_) {
      spdlog::info("head: {} is back", params_.head.device);
      head_failure_logged_ = false;
    }
    head_backoff_.succeeded();
    head_shown_ = false;
    return;  // the set-up was this tick's writes; the frame follows on the next
  }
  if (head_shown_ && face.changes == head_changes_) {
    return;
  }
  if (!head_.show(face.bitmap)) {
    if (!head_failure_logged_) {
      spdlog::warn("{}; the face is dark, the robot plays on; reopening with back-off", head_.error());
      head_failure_logged_ = true;
    }
    head_backoff_.failed(now);
    return;
  }
  if (head_.written()) {
    head_shown_ = true;
    head_changes_ = face.changes;
  }
}

DeviceHealth RobotDevices::health() const {
  DeviceHealth h;
  h.laser = supervisor_.state(kLaser);
  h.laser_scans = laser_.counters().scans;
  h.laser_connects = laser_.counters().connects;
  h.laser_closes = laser_.counters().closes;
  h.drives = supervisor_.state(kDrives);
  const DriveTotals& d = drives_.totals();
  h.drive_faults = d.faults;
  h.drive_recoveries = d.recoveries;
  h.can_tx = d.can_tx;
  h.can_rx = d.can_rx;
  h.stopped_ticks = d.stopped_ticks;
  h.cup = supervisor_.state(kCup);
  h.cup_events = cup_.events();
  h.drive_opens = supervisor_.activations(kDrives);
  h.cup_opens = supervisor_.activations(kCup);
  h.head = head_.is_open() ? DeviceState::kOk : DeviceState::kMissing;
  h.head_opens = head_.counters().opens;
  h.head_frames = head_.counters().frames;
  h.head_failures = head_.counters().failures;
  return h;
}

void RobotDevices::log_health() const {
  const DeviceHealth h = health();
  spdlog::info(
      "devices: laser={} drives={} cup={} laser_scans={} laser_connects={} laser_closes={} drive_opens={} "
      "drive_faults={} drive_recoveries={} can_tx={} can_rx={} cup_opens={} cup_events={} stopped_ticks={} "
      "head={} head_opens={} head_frames={} head_failures={}",
      device_state_name(h.laser), device_state_name(h.drives), device_state_name(h.cup), h.laser_scans,
      h.laser_connects, h.laser_closes, h.drive_opens, h.drive_faults, h.drive_recoveries, h.can_tx, h.can_rx,
      h.cup_opens, h.cup_events, h.stopped_ticks, params_.head.enabled ? device_state_name(h.head) : "off",
      h.head_opens, h.head_frames, h.head_failures);
}

}  // namespace robogame::app
