#include "app/robogame/device_adapters.hpp"

#include <poll.h>

#include <string>

#include <spdlog/spdlog.h>

namespace robogame::app {

namespace {

// True when the peer of the transport's socket hung up (the rig's bus went away). Never fails.
bool peer_hung_up(int fd) {
  pollfd p{fd, 0, 0};
  return ::poll(&p, 1, 0) == 1 && (p.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0;
}

DeviceReturn ok_or_fault(bool ok) {
  return ok ? DeviceReturn::kOk : DeviceReturn::kFault;
}

}  // namespace

// --- drives

bool DriveDevice::configure(core::TimePoint /*now*/, bool log_failure) {
  std::string error;
  transport_ =
      hal::can::CanTransport::open(params_.can, hal::drive::DriveBus::receive_filters(params_.drives), error);
  if (!transport_) {
    if (log_failure) {
      spdlog::error("drives: {} (check [can] interface = \"{}\"); retrying with back-off", error,
                    params_.can.interface);
    }
    return false;
  }
  bus_ = std::make_unique<hal::drive::DriveBus>(params_.drives, *transport_);
  return true;
}

void DriveDevice::cleanup() {
  if (transport_) {
    transport_->flush_log();
  }
  bus_.reset();  // the bus refers to its transport: it goes first
  transport_.reset();
}

bool DriveDevice::activate(core::TimePoint /*now*/) {
  return bus_ != nullptr;  // the bring-up is the bus's own state machine, stepped by read() and write()
}

void DriveDevice::update_totals() {
  totals_.faults = retired_.faults + bus_->counters().faults;
  totals_.recoveries = retired_.recoveries + bus_->counters().recoveries;
  totals_.can_tx = retired_.can_tx + transport_->counters().tx_frames;
  totals_.can_rx = retired_.can_rx + transport_->counters().rx_frames;
  totals_.stopped_ticks = stopped_ticks_;
}

DeviceReturn DriveDevice::read(core::TimePoint now, controller::Inputs& in) {
  if (!bus_->running() && peer_hung_up(transport_->fd())) {
    spdlog::warn("drives: the bus {} hung up; reopening with back-off", params_.can.interface);
    update_totals();
    retired_ = totals_;  // the next bus counts from 0; cleanup() on the helper destroys this one
    odometry_.update(hal::drive::WheelFeedback{});  // invalid: the next bus starts afresh, no jump
    fill_absent(in);
    return DeviceReturn::kLost;
  }
  bus_->read(now);
  odometry_.update(bus_->feedback());
  in.odometry = odometry_.pose();
  in.drives = bus_->status();
  update_totals();
  return ok_or_fault(in.drives.ok);
}

DeviceReturn DriveDevice::write(core::TimePoint now, const controller::Outputs& out) {
  std::array<double, hal::drive::kDrives> rpm{};
  if (out.stop_reasons == controller::kStopNone) {
    rpm = out.wheel_rpm;
  } else {
    ++stopped_ticks_;
  }
  bus_->write(now, rpm);
  update_totals();
  return ok_or_fault(bus_->running());
}

bool DriveDevice::deactivate(core::TimePoint now) {
  if (!bus_->stop_step(now, params_.stop_ramp)) {
    return false;
  }
  if (bus_->disabled()) {
    disabled_ = true;
    spdlog::info("drives: stopped and disabled");
  }
  update_totals();
  transport_->flush_log();
  return true;
}

void DriveDevice::fill_absent(controller::Inputs& in) const {
  in.drives = {false, {}};
  in.odometry = odometry_.pose();
}

// --- cup switch

bool CupDevice::configure(core::TimePoint now, bool log_failure) {
  std::string error;
  switch_ = hal::gpio::CupSwitch::open(now, params_, error);
  if (!switch_) {
    if (log_failure) {
      spdlog::error("{} (check [cup] source = \"{}\", chip, line); retrying with back-off", error,
                    params_.source);
    }
    return false;
  }
  return true;
}

bool CupDevice::activate(core::TimePoint /*now*/) {
  retired_events_ += live_events_;
  live_events_ = 0;
  return switch_ != nullptr;
}

DeviceReturn CupDevice::read(core::TimePoint now, controller::Inputs& in) {
  switch_->poll(now);
  in.ball_in_cup = switch_->ball_in_cup();
  in.cup = switch_->status(now);
  live_events_ = switch_->counters().events;
  return ok_or_fault(in.cup.ok);
}

DeviceReturn CupDevice::write(core::TimePoint /*now*/, const controller::Outputs& /*out*/) {
  return DeviceReturn::kOk;  // nothing to send: read() gave the verdict
}

bool CupDevice::deactivate(core::TimePoint /*now*/) {
  return true;
}

void CupDevice::fill_absent(controller::Inputs& in) const {
  in.ball_in_cup = false;
  in.cup = {false, {}};
}

// --- laser

bool LaserDevice::configure(core::TimePoint now, bool log_failure) {
  if (!driver_.open(now)) {
    if (log_failure) {
      spdlog::error("laser: {} (check [laser] device = \"{}\"); retrying with back-off", driver_.last_error(),
                    params_.device);
    }
    return false;
  }
  return true;
}

bool LaserDevice::activate(core::TimePoint /*now*/) {
  counters_ = driver_.counters();
  return driver_.state() != hal::urg::UrgState::kClosed;
}

DeviceReturn LaserDevice::read(core::TimePoint now, controller::Inputs& in) {
  // At most one poll(2) and a few read(2)s.
  const hal::urg::PollResult r = driver_.poll(now);
  counters_ = driver_.counters();
  if (driver_.state() == hal::urg::UrgState::kClosed) {
    spdlog::error("laser: {} is gone ({}; check [laser] device); reopening with back-off", params_.device,
                  hal::urg::to_string(driver_.last_fault()));
    fill_absent(in);
    return DeviceReturn::kLost;
  }
  in.new_scan = r.status == hal::urg::PollStatus::kScan ? r.scan : nullptr;
  // What the adapter saw: streaming or not, and the newest scan's stamp; the core judges its age.
  const bool streaming = driver_.streaming();
  in.laser = {streaming, streaming ? driver_.last_scan().stamp : core::TimePoint{}};
  return ok_or_fault(streaming);
}

DeviceReturn LaserDevice::write(core::TimePoint /*now*/, const controller::Outputs& out) {
  return ok_or_fault(driver_.streaming() && (out.stop_reasons & controller::kStopLaserStale) == 0U);
}

bool LaserDevice::deactivate(core::TimePoint /*now*/) {
  driver_.close();  // QT: the sensor stops streaming
  counters_ = driver_.counters();
  return true;
}

void LaserDevice::fill_absent(controller::Inputs& in) const {
  in.new_scan = nullptr;
  in.laser = {false, {}};
}

}  // namespace robogame::app
