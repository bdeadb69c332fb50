#pragma once
// The robot's real devices as the loop's `Devices`: wiring only. The wheel drives, the cup switch and the
// laser are LifecycleDevices (device_adapters.hpp) under one DeviceSupervisor (one back-off policy, one
// helper thread that opens and disposes of them; device_supervisor.hpp); the head's LED matrix, which is
// never a stop reason and opens without allocating, is driven here on the loop thread with the same
// back-off. Each tick read() fills controller::Inputs with what the adapters report and write() sends the
// wheel setpoints (zero on any stop reason) and the face's frame.

#include <chrono>
#include <cstdint>

#include "app/robogame/device_adapters.hpp"
#include "app/robogame/device_supervisor.hpp"
#include "app/robogame/devices.hpp"
#include "firmware/motion/kinematics.hpp"
#include "hal/can/can_transport.hpp"
#include "hal/drive/drive_bus.hpp"
#include "hal/gpio/cup_switch.hpp"
#include "hal/head/head_display.hpp"
#include "hal/urg/urg_driver.hpp"

namespace robogame::app {

struct RobotDevicesParams {
  hal::can::CanParams can;
  hal::drive::DriveParams drives;
  hal::gpio::CupSwitchParams cup;
  // The driver's own back-off (backoff_initial/backoff_max) is not used: the supervisor reopens it.
  hal::urg::UrgParams laser;
  // The head's LED matrix: never a stop reason; lost, it is reopened with the same back-off.
  hal::head::HeadParams head;
  motion::OmniModel model;  // wheel rpm -> body twist for the odometry
  // One reopen policy for every device ([devices] reopen_initial_s, reopen_max_s).
  core::Duration reopen_min = core::from_seconds(0.1);
  core::Duration reopen_max = core::from_seconds(1.0);
  // SIGTERM: zero setpoints for at most this long (until the wheels stand) before disabling the drives.
  core::Duration stop_ramp = core::from_seconds(0.5);
};

struct DeviceHealth {
  DeviceState laser = DeviceState::kMissing;
  DeviceState drives = DeviceState::kMissing;
  DeviceState cup = DeviceState::kMissing;
  DeviceState head = DeviceState::kMissing;  // also when [head] enabled = false
  std::uint64_t drive_opens = 0;             // activations of the drives (a transport and bus opened)
  std::uint64_t cup_opens = 0;
  std::uint64_t drive_faults = 0;  // DriveBus stops
  std::uint64_t drive_recoveries = 0;
  std::uint64_t can_tx = 0;
  std::uint64_t can_rx = 0;
  std::uint64_t cup_events = 0;
  std::uint64_t laser_scans = 0;     // scans handed to the core
  std::uint64_t laser_connects = 0;  // streaming starts
  std::uint64_t laser_closes = 0;    // the port closed after a fault (unplug, timeout, sensor fault...)
  std::uint64_t stopped_ticks = 0;   // ticks written with zero setpoints because of a stop reason
  std::uint64_t head_opens = 0;
  std::uint64_t head_frames = 0;    // frames written to the head's chip
  std::uint64_t head_failures = 0;  // failed opens and writes
};

class RobotDevices final : public Devices {
 public:
  // The supervisor's index of each device: read, written and deactivated in this order.
  static constexpr std::size_t kDrives = 0;
  static constexpr std::size_t kCup = 1;
  static constexpr std::size_t kLaser = 2;

  explicit RobotDevices(const RobotDevicesParams& params);
  ~RobotDevices() override = default;
  RobotDevices(const RobotDevices&) = delete;
  RobotDevices& operator=(const RobotDevices&) = delete;

  // Opens every device once (start-up, on the caller's thread) and starts the supervisor's helper. Each
  // failure is logged as one error line naming the device and the configuration key to check. Returns
  // true when all opened; false leaves the missing ones to be retried by read().
  bool open(core::TimePoint now);

  void read(core::TimePoint now, controller::Inputs& in) override;
  void write(core::TimePoint now, const controller::Outputs& out) override;
  void log_health() const override;

  // One step of the orderly stop for SIGTERM, called every period after the loop has ended: the
  // supervisor deactivates the devices in order (the drives: zero setpoints until the wheels stand, at
  // most params.stop_ramp, then the drive bus's disable sequence; the laser: QT). Returns true when the
  // stop is complete (at once when nothing is active); never fails.
  bool shutdown_step(core::TimePoint now) { return supervisor_.deactivate_step(now); }
  // True when the drives were running at the start of the stop and were sent disable and shutdown.
  bool drives_disabled() const { return drives_.disabled(); }

  DeviceHealth health() const;
  // The latest drive error line (empty when none or while the drives are not active). Never fails.
  const char* drive_error() const { return supervisor_.active(kDrives) ? drives_.error() : ""; }
  // The laser's driver: read it only while no open runs (tests: after wait_for_opener).
  const hal::urg::UrgDriver& laser() const { return laser_.driver(); }
  const DeviceSupervisor& supervisor() const { return supervisor_; }
  // For tests with a synthetic clock: waits (at most `timeout`) until the helper has run every requested
  // open. Returns true when it has.
  bool wait_for_opener(std::chrono::milliseconds timeout) const {
    return supervisor_.wait_until_settled(timeout);
  }

 private:
  // The face's frame to the head: at most one write per tick, only when the frame changed.
  void write_head(core::TimePoint now, const face::FaceOutput& face);
  void head_open_failed(core::TimePoint now);  // warns once, schedules the next try

  RobotDevicesParams params_;
  DriveDevice drives_;
  CupDevice cup_;
  LaserDevice laser_;

  // The head is opened on the loop's thread: a few system calls, no allocation (HeadDisplay).
  hal::head::HeadDisplay head_;
  Backoff head_backoff_;
  bool head_failure_logged_ = false;
  bool head_shown_ = false;  // the frame of head_changes_ is on the chip
  std::uint32_t head_changes_ = 0;

  // Last member: destroyed (its helper joined, the devices cleaned up) first, while the devices exist.
  DeviceSupervisor supervisor_;
};

}  // namespace robogame::app
