#include "app/robogame/robot_devices.hpp"

#include <poll.h>

#include <algorithm>
#include <cmath>

#include <spdlog/spdlog.h>

#include "hal/clock/monotonic_clock.hpp"

namespace robogame::app {

namespace {

// True when the peer of the transport's socket hung up (the rig's bus went away). Never fails.
bool peer_hung_up(int fd) {
  pollfd p{fd, 0, 0};
  return ::poll(&p, 1, 0) == 1 && (p.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0;
}

// The laser's parameters with the reopen back-off of every device.
hal::urg::UrgParams with_reopen_backoff(hal::urg::UrgParams laser, const RobotDevicesParams& p) {
  laser.backoff_initial = p.reopen_min;
  laser.backoff_max = p.reopen_max;
  return laser;
}

}  // namespace

const char* device_state_name(DeviceState state) {
  switch (state) {
    case DeviceState::kMissing:
      return "missing";
    case DeviceState::kFault:
      return "fault";
    case DeviceState::kOk:
      return "ok";
  }
  return "?";
}

RobotDevices::RobotDevices(const RobotDevicesParams& params)
    : params_(params),
      laser_(with_reopen_backoff(params.laser, params)),
      head_(params.head),
      odometry_(params.model) {
  opener_.set_job(DeviceOpener::kDrives, [this](core::TimePoint now) { open_drives_job(now); });
  opener_.set_job(DeviceOpener::kCup, [this](core::TimePoint now) { open_cup_job(now); });
  // The laser's port is closed while this runs: poll() then only tries to open it (libserialport
  // allocates) and, when that works, sends the wake-up bytes; the loop takes over from the drain on.
  opener_.set_job(DeviceOpener::kLaser, [this](core::TimePoint now) { (void)laser_.poll(now); });
  opener_.start();
}

RobotDevices::~RobotDevices() = default;

bool RobotDevices::open(core::TimePoint now) {
  // Start-up: the jobs run right here, on the caller's thread.
  open_drives_job(now);
  adopt_drives(now);
  open_cup_job(now);
  adopt_cup(now);
  // The laser opens on its first poll; its connect sequence then runs over the next ticks.
  (void)laser_.poll(now);
  laser_counters_ = laser_.counters();
  if (laser_.last_fault() == hal::urg::UrgFault::kOpenFailed) {
    spdlog::error("laser: {} (check [laser] device = \"{}\"); retrying with back-off", laser_.last_error(),
                  params_.laser.device);
    laser_missing_logged_ = true;
  }
  // The head: a missing one is a warning, the robot plays with a dark face.
  if (params_.head.enabled && !head_.open()) {
    head_open_failed(now);
  }
  return bus_ != nullptr && cup_ != nullptr && laser_.state() != hal::urg::UrgState::kClosed;
}

void RobotDevices::schedule_retry(core::TimePoint now, Backoff& b) const {
  b.delay =
      b.delay == core::Duration::zero() ? params_.reopen_min : std::min(b.delay * 2, params_.reopen_max);
  b.next = now + b.delay;
}

void RobotDevices::open_drives_job(core::TimePoint /*now*/) {
  if (dead_transport_) {
    dead_transport_->flush_log();
  }
  dead_bus_.reset();  // the bus refers to its transport: it goes first
  dead_transport_.reset();
  std::string error;
  new_transport_ =
      hal::can::CanTransport::open(params_.can, hal::drive::DriveBus::receive_filters(params_.drives), error);
  if (!new_transport_) {
    if (!drive_failure_logged_) {
      spdlog::error("drives: {} (check [can] interface = \"{}\"); retrying with back-off", error,
                    params_.can.interface);
      drive_failure_logged_ = true;
    }
    return;
  }
  new_bus_ = std::make_unique<hal::drive::DriveBus>(params_.drives, *new_transport_);
  if (drive_failure_logged_) {
    spdlog::info("drives: {} is back", params_.can.interface);
    drive_failure_logged_ = false;
  }
}

void RobotDevices::adopt_drives(core::TimePoint now) {
  if (!new_bus_) {
    schedule_retry(now, drive_backoff_);
    return;
  }
  transport_ = std::move(new_transport_);
  bus_ = std::move(new_bus_);
  ++drive_opens_;
  drive_backoff_ = Backoff{};
}

void RobotDevices::open_cup_job(core::TimePoint now) {
  std::string error;
  new_cup_ = hal::gpio::CupSwitch::open(now, params_.cup, error);
  if (!new_cup_) {
    if (!cup_failure_logged_) {
      spdlog::error("{} (check [cup] source = \"{}\", chip, line); retrying with back-off", error,
                    params_.cup.source);
      cup_failure_logged_ = true;
    }
    return;
  }
  if (cup_failure_logged_) {
    spdlog::info("cup switch: {} is back", params_.cup.source);
    cup_failure_logged_ = false;
  }
}

void RobotDevices::adopt_cup(core::TimePoint now) {
  if (!new_cup_) {
    schedule_retry(now, cup_backoff_);
    return;
  }
  cup_ = std::move(new_cup_);
  ++cup_opens_;
  cup_backoff_ = Backoff{};
}

void RobotDevices::drop_drives() {
  if (bus_) {
    old_faults_ += bus_->counters().faults;
    old_recoveries_ += bus_->counters().recoveries;
  }
  if (transport_) {
    old_tx_ += transport_->counters().tx_frames;
    old_rx_ += transport_->counters().rx_frames;
  }
  // No drives job runs while a bus is in use, so the helper is not touching these: it flushes the CAN log
  // and destroys them before its next open.
  dead_bus_ = std::move(bus_);
  dead_transport_ = std::move(transport_);
  odometry_.update(hal::drive::WheelFeedback{});  // invalid: the next bus starts afresh, no jump
}

void RobotDevices::read(core::TimePoint now, controller::Inputs& in) {
  // Drives.
  if (opener_.done(DeviceOpener::kDrives)) {
    adopt_drives(now);
    opener_.release(DeviceOpener::kDrives);
  }
  if (!bus_ && !opener_.busy(DeviceOpener::kDrives) && now >= drive_backoff_.next) {
    (void)opener_.request(DeviceOpener::kDrives, now);
  }
  if (bus_ && !bus_->running() && peer_hung_up(transport_->fd())) {
    spdlog::warn("drives: the bus {} hung up; reopening", params_.can.interface);
    drop_drives();
    schedule_retry(now, drive_backoff_);
  }
  if (bus_) {
    bus_->read(now);
    odometry_.update(bus_->feedback());
    in.odometry = odometry_.pose();
    in.drives = bus_->status();
  } else {
    in.drives = {false, {}};
    in.odometry = odometry_.pose();
  }

  // Cup switch.
  if (opener_.done(DeviceOpener::kCup)) {
    adopt_cup(now);
    opener_.release(DeviceOpener::kCup);
  }
  if (!cup_ && !opener_.busy(DeviceOpener::kCup) && now >= cup_backoff_.next) {
    (void)opener_.request(DeviceOpener::kCup, now);
  }
  if (cup_) {
    cup_->poll(now);
    in.ball_in_cup = cup_->ball_in_cup();
    in.cup = cup_->status(now);
    cup_ok_ = in.cup.ok;
  } else {
    in.ball_in_cup = false;
    in.cup = {false, {}};
  }

  read_laser(now, in);
}

DeviceState RobotDevices::laser_state() const {
  using hal::urg::UrgFault;
  if (laser_.state() == hal::urg::UrgState::kClosed) {
    // Gone (unplugged, never there): missing. Closed after a protocol or sensor fault: fault.
    const UrgFault f = laser_.last_fault();
    return f == UrgFault::kNone || f == UrgFault::kOpenFailed || f == UrgFault::kHangup ||
                   f == UrgFault::kIoError
               ? DeviceState::kMissing
               : DeviceState::kFault;
  }
  // Connecting: fault. Streaming with a scan the core found too old: fault, by the core's latest verdict
  // (kept by write()), the one judgement of staleness.
  return !laser_.streaming() || laser_judged_stale_ ? DeviceState::kFault : DeviceState::kOk;
}

void RobotDevices::read_laser(core::TimePoint now, controller::Inputs& in) {
  in.new_scan = nullptr;
  in.laser = {false, {}};
  if (laser_with_opener_) {
    if (!opener_.done(DeviceOpener::kLaser)) {
      return;  // the helper is opening the port: the laser is not there yet (laser_state_ stays)
    }
    opener_.release(DeviceOpener::kLaser);
    laser_with_opener_ = false;
  }
  if (laser_.state() == hal::urg::UrgState::kClosed) {
    // Opening the port allocates: the helper does it once the driver's back-off has passed.
    if (now >= laser_.next_deadline() && opener_.request(DeviceOpener::kLaser, now)) {
      laser_counters_ = laser_.counters();
      laser_with_opener_ = true;
      return;
    }
  } else {
    // At most one poll(2) and a few read(2)s. A fault closes the port; the reopen goes to the helper.
    const hal::urg::PollResult r = laser_.poll(now);
    in.new_scan = r.status == hal::urg::PollStatus::kScan ? r.scan : nullptr;
    // What the adapter saw: streaming or not, and the newest scan's stamp; the core judges its age.
    const bool streaming = laser_.streaming();
    in.laser = {streaming, streaming ? laser_.last_scan().stamp : core::TimePoint{}};
  }
  laser_counters_ = laser_.counters();

  const DeviceState state = laser_state();
  if (state == DeviceState::kMissing && laser_state_ != DeviceState::kMissing && !laser_missing_logged_) {
    spdlog::error("laser: {} is gone ({}; check [laser] device); retrying with back-off",
                  params_.laser.device, hal::urg::to_string(laser_.last_fault()));
    laser_missing_logged_ = true;
  } else if (state == DeviceState::kOk && laser_state_ != DeviceState::kOk && laser_missing_logged_) {
    spdlog::info("laser: {} is back", params_.laser.device);
    laser_missing_logged_ = false;
  }
  laser_state_ = state;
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
  schedule_retry(now, head_backoff_);
}

void RobotDevices::write_head(core::TimePoint now, const face::FaceOutput& face) {
  if (!params_.head.enabled) {
    return;
  }
  if (!head_.is_open()) {
    if (now < head_backoff_.next) {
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
    head_backoff_ = Backoff{};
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
    schedule_retry(now, head_backoff_);
    return;
  }
  if (head_.written()) {
    head_shown_ = true;
    head_changes_ = face.changes;
  }
}

void RobotDevices::write(core::TimePoint now, const controller::Outputs& out) {
  // The health shows the core's verdict of this tick (the one judgement of the laser's staleness).
  laser_judged_stale_ = (out.stop_reasons & controller::kStopLaserStale) != 0U;
  if (laser_state_ != DeviceState::kMissing && !laser_with_opener_) {
    laser_state_ = laser_state();
  }
  write_head(now, out.face);
  if (!bus_) {
    return;
  }
  std::array<double, hal::drive::kDrives> rpm{};
  if (out.stop_reasons == controller::kStopNone) {
    rpm = out.wheel_rpm;
  } else {
    ++stopped_ticks_;
  }
  bus_->write(now, rpm);
}

bool RobotDevices::shutdown_step(core::TimePoint now) {
  if (!bus_) {
    stop_phase_ = StopPhase::kDone;
  }
  switch (stop_phase_) {
    case StopPhase::kIdle:
      stop_started_ = now;
      stop_phase_ = bus_->running() ? StopPhase::kRamp : StopPhase::kDone;
      [[fallthrough]];
    case StopPhase::kRamp: {
      if (stop_phase_ == StopPhase::kDone) {
        break;
      }
      bus_->read(now);
      const hal::drive::WheelFeedback fb = bus_->feedback();
      const bool standing = fb.valid && std::all_of(fb.motor_rpm.begin(), fb.motor_rpm.end(),
                                                    [](double r) { return std::fabs(r) < 1.0; });
      if (!bus_->running()) {
        stop_phase_ = StopPhase::kDone;  // a fault stopped the drives meanwhile: they got a quick stop
        break;
      }
      if (!standing && now - stop_started_ < params_.stop_ramp) {
        bus_->write(now, std::array<double, hal::drive::kDrives>{});
        return false;
      }
      stop_phase_ = StopPhase::kDisable;
      [[fallthrough]];
    }
    case StopPhase::kDisable: {
      // The drive bus owns the disable sequence: one step per period (disable operation, then shutdown).
      if (!bus_->disable_step(now)) {
        return false;
      }
      drives_disabled_ = true;
      stop_phase_ = StopPhase::kDone;
      spdlog::info("drives: stopped and disabled");
      break;
    }
    case StopPhase::kDone:
      break;
  }
  if (transport_) {
    transport_->flush_log();
  }
  return true;
}

DeviceHealth RobotDevices::health() const {
  DeviceHealth h;
  h.laser = laser_state_;
  h.laser_scans = laser_counters_.scans;  // a copy: the helper may be opening the port right now
  h.laser_connects = laser_counters_.connects;
  h.laser_closes = laser_counters_.closes;
  if (bus_) {
    h.drives = bus_->running() ? DeviceState::kOk : DeviceState::kFault;
    h.drive_faults = old_faults_ + bus_->counters().faults;
    h.drive_recoveries = old_recoveries_ + bus_->counters().recoveries;
  } else {
    h.drive_faults = old_faults_;
    h.drive_recoveries = old_recoveries_;
  }
  h.can_tx = old_tx_ + (transport_ ? transport_->counters().tx_frames : 0);
  h.can_rx = old_rx_ + (transport_ ? transport_->counters().rx_frames : 0);
  if (cup_) {
    h.cup = cup_ok_ ? DeviceState::kOk : DeviceState::kFault;
    h.cup_events = cup_->counters().events;
  }
  h.drive_opens = drive_opens_;
  h.cup_opens = cup_opens_;
  h.stopped_ticks = stopped_ticks_;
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

const char* RobotDevices::drive_error() const {
  return bus_ ? bus_->error() : "";
}

}  // namespace robogame::app
