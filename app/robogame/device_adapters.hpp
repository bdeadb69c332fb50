#pragma once
// The robot's three supervised devices as LifecycleDevices (device_lifecycle.hpp): each wraps its hal
// adapter, fills its part of controller::Inputs with what the adapter saw, and leaves every judgement of
// staleness to the core. None of them speaks a device protocol itself: the drives' is hal/drive's,
// SCIP is hal/urg's, the GPIO events hal/gpio's.
//
// Counters the health line reports are copied on the loop thread while the device is active, so that
// reading them never races a configure running on the helper.

#include <array>
#include <cstdint>
#include <memory>

#include "app/robogame/device_lifecycle.hpp"
#include "firmware/motion/kinematics.hpp"
#include "firmware/motion/wheel_odometry.hpp"
#include "hal/can/can_transport.hpp"
#include "hal/drive/drive_bus.hpp"
#include "hal/gpio/cup_switch.hpp"
#include "hal/urg/urg_driver.hpp"

namespace robogame::app {

struct DriveDeviceParams {
  hal::can::CanParams can;
  hal::drive::DriveParams drives;
  motion::OmniModel model;  // wheel rpm -> body twist for the odometry
  // The orderly stop: zero setpoints for at most this long (until the wheels stand), then the disable.
  core::Duration stop_ramp = core::from_seconds(0.5);
};

// Counted over every bus instance of the run (a reopened bus starts its own counters at 0).
struct DriveTotals {
  std::uint64_t faults = 0;  // DriveBus stops
  std::uint64_t recoveries = 0;
  std::uint64_t can_tx = 0;
  std::uint64_t can_rx = 0;
  std::uint64_t stopped_ticks = 0;  // ticks written with zero setpoints because of a stop reason
};

// The wheel drives: a CanTransport ("can0" or the rig's "unix:/path") and a DriveBus on it. Lost when the
// transport's peer hangs up while the bus is not running (the rig's bus went away). The odometry lives as
// long as this object, so the pose holds across a reopened bus.
class DriveDevice final : public LifecycleDevice {
 public:
  explicit DriveDevice(const DriveDeviceParams& params) : params_(params), odometry_(params.model) {}

  const char* name() const override { return "drives"; }
  bool configure(core::TimePoint now, bool log_failure) override;
  void cleanup() override;
  bool activate(core::TimePoint now) override;
  // drives = the bus's status (ok while all three run; stamp = the oldest TPDO1), odometry.
  DeviceReturn read(core::TimePoint now, controller::Inputs& in) override;
  // Outputs::wheel_rpm, or zero on every wheel when the tick has any stop reason.
  DeviceReturn write(core::TimePoint now, const controller::Outputs& out) override;
  // DriveBus::stop_step (zero setpoints until the wheels stand, then the bus's disable sequence), then the
  // CAN log is flushed.
  bool deactivate(core::TimePoint now) override;
  void fill_absent(controller::Inputs& in) const override;

  // True when the orderly stop sent the disable sequence (the drives were running). Never fails.
  bool disabled() const { return disabled_; }
  const DriveTotals& totals() const { return totals_; }
  // The bus's latest error line; only while active (the loop's side). Never fails.
  const char* error() const { return bus_ ? bus_->error() : ""; }

 private:
  void update_totals();

  DriveDeviceParams params_;
  // Made by configure() on the helper, destroyed by cleanup() there (the bus refers to its transport).
  std::unique_ptr<hal::can::CanTransport> transport_;
  std::unique_ptr<hal::drive::DriveBus> bus_;
  motion::WheelOdometry odometry_;
  DriveTotals retired_;  // of the bus instances already lost
  DriveTotals totals_;
  std::uint64_t stopped_ticks_ = 0;
  bool disabled_ = false;
};

// The ball-in-cup switch (a GPIO line or the rig's event FIFO). Never lost once open: a failing source
// makes its status not ok (kFault).
class CupDevice final : public LifecycleDevice {
 public:
  explicit CupDevice(const hal::gpio::CupSwitchParams& params) : params_(params) {}

  const char* name() const override { return "cup"; }
  bool configure(core::TimePoint now, bool log_failure) override;
  void cleanup() override { switch_.reset(); }
  bool activate(core::TimePoint now) override;
  // ball_in_cup as read (the core settles it), cup = the switch's status.
  DeviceReturn read(core::TimePoint now, controller::Inputs& in) override;
  DeviceReturn write(core::TimePoint now, const controller::Outputs& out) override;
  bool deactivate(core::TimePoint now) override;
  void fill_absent(controller::Inputs& in) const override;

  // Edge events over every open of the run. Never fails.
  std::uint64_t events() const { return retired_events_ + live_events_; }

 private:
  hal::gpio::CupSwitchParams params_;
  std::unique_ptr<hal::gpio::CupSwitch> switch_;
  std::uint64_t retired_events_ = 0;
  std::uint64_t live_events_ = 0;
};

// The URG-04LX: one UrgDriver for the whole run. configure() opens its port (libserialport allocates) and
// sends the wake-up; read() polls it, which runs the connect sequence and then streams. Lost when the
// driver closes the port (unplugged, scan timeout, protocol or sensor fault); the supervisor's back-off,
// not the driver's, decides when it is opened again.
class LaserDevice final : public LifecycleDevice {
 public:
  explicit LaserDevice(const hal::urg::UrgParams& params) : params_(params), driver_(params) {}

  const char* name() const override { return "laser"; }
  bool configure(core::TimePoint now, bool log_failure) override;
  void cleanup() override { driver_.close(); }
  bool activate(core::TimePoint now) override;
  // new_scan = the scan that arrived since the last tick (else null); laser = streaming, stamp = the newest
  // scan's mapped time. kFault while connecting.
  DeviceReturn read(core::TimePoint now, controller::Inputs& in) override;
  // kFault on a tick whose core judged the scan stale (the one judgement of its age).
  DeviceReturn write(core::TimePoint now, const controller::Outputs& out) override;
  bool deactivate(core::TimePoint now) override;
  void fill_absent(controller::Inputs& in) const override;

  // The driver's counters as of the latest tick the loop owned it. Never fails.
  const hal::urg::UrgCounters& counters() const { return counters_; }
  // The driver itself: read it only while no configure runs (tests: after wait_until_settled).
  const hal::urg::UrgDriver& driver() const { return driver_; }

 private:
  hal::urg::UrgParams params_;
  hal::urg::UrgDriver driver_;
  hal::urg::UrgCounters counters_;
};

}  // namespace robogame::app
