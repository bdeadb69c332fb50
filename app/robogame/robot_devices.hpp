#pragma once
// The robot's real devices as the loop's `Devices`: the wheel drives (DriveBus over a CanTransport, "can0"
// or the rig's "unix:/path"), the cup switch (GPIO line or the rig's event FIFO) and the laser (hal/urg's
// UrgDriver on a serial device). Each tick read() fills controller::Inputs with what the adapters report
// (status and stamps, a new scan, wheel odometry, the cup level as read (the core settles it)) and write()
// sends the wheel setpoints: the core's Outputs::wheel_rpm, or zero on every wheel when the tick has any stop
// reason.
//
// A device that cannot be opened (or whose transport the peer closed) is reported missing: its status is
// not ok, so the core stops the robot, and the adapter is opened again with a doubling back-off between
// reopen_min and reopen_max, the same for every device (the laser's driver runs it in its own state
// machine, given these two values). Opening allocates (the transport, the
// bus state machine, libserialport's port, the CAN log's thread): after start-up that work runs on a
// helper thread (DeviceOpener), which also destroys a dropped bus, so read() and write() neither allocate
// nor free on any tick, the recovery path included.

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "app/robogame/device_opener.hpp"
#include "app/robogame/devices.hpp"
#include "firmware/motion/kinematics.hpp"
#include "hal/can/can_transport.hpp"
#include "hal/drive/drive_bus.hpp"
#include "firmware/motion/wheel_odometry.hpp"
#include "hal/gpio/cup_switch.hpp"
#include "hal/head/head_display.hpp"
#include "hal/urg/urg_driver.hpp"

namespace robogame::app {

struct RobotDevicesParams {
  hal::can::CanParams can;
  hal::drive::DriveParams drives;
  hal::gpio::CupSwitchParams cup;
  // The laser's driver reopens its port itself; its backoff_initial/backoff_max are replaced by reopen_min
  // and reopen_max.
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

enum class DeviceState : std::uint8_t {
  kMissing,  // not opened (or closed by the peer); retried with back-off
  kFault,    // opened, but reporting a fault or stale data
  kOk,
};

// Returns "missing", "fault" or "ok". Never fails.
const char* device_state_name(DeviceState state);

struct DeviceHealth {
  DeviceState laser = DeviceState::kMissing;
  DeviceState drives = DeviceState::kMissing;
  DeviceState cup = DeviceState::kMissing;
  DeviceState head = DeviceState::kMissing;  // also when [head] enabled = false
  std::uint64_t drive_opens = 0;             // successful opens of the CAN transport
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
  explicit RobotDevices(const RobotDevicesParams& params);
  ~RobotDevices() override;
  RobotDevices(const RobotDevices&) = delete;
  RobotDevices& operator=(const RobotDevices&) = delete;

  // Opens every device once (start-up). Each failure is logged as one error line naming the device and the
  // configuration key to check. Returns true when all opened; false leaves the missing ones to be retried
  // by read().
  bool open(core::TimePoint now);

  void read(core::TimePoint now, controller::Inputs& in) override;
  void write(core::TimePoint now, const controller::Outputs& out) override;
  void log_health() const override;

  // One step of the orderly stop for SIGTERM, called every period after the loop has ended: zero setpoints
  // until the wheels stand (at most params.stop_ramp), then the drive bus's disable sequence
  // (DriveBus::disable_step, two periods), then the CAN log is flushed. Returns true when the stop is
  // complete (at once when the drives are missing); never fails.
  bool shutdown_step(core::TimePoint now);
  // True when the drives were running at the start of the stop and were sent disable and shutdown.
  bool drives_disabled() const { return drives_disabled_; }

  DeviceHealth health() const;
  // The latest drive error line (empty when none). Never fails.
  const char* drive_error() const;
  const hal::urg::UrgDriver& laser() const { return laser_; }
  hal::drive::DriveBus* drive_bus() { return bus_.get(); }
  // For tests with a synthetic clock: waits (at most `timeout`) until the helper has run every requested
  // open. Returns true when it has.
  bool wait_for_opener(std::chrono::milliseconds timeout) const {
    return opener_.wait_until_settled(timeout);
  }

 private:
  // Jobs: run by the helper thread after start-up (by open() itself before); results in the new_* members.
  void open_drives_job(core::TimePoint now);
  void open_cup_job(core::TimePoint now);
  // Loop side: takes a finished job's results (pointer moves only) or schedules the next try.
  void adopt_drives(core::TimePoint now);
  void adopt_cup(core::TimePoint now);
  void drop_drives();
  void read_laser(core::TimePoint now, controller::Inputs& in);
  // The face's frame to the head: at most one write per tick, only when the frame changed.
  void write_head(core::TimePoint now, const face::FaceOutput& face);
  DeviceState laser_state() const;

  struct Backoff {
    core::TimePoint next{};
    core::Duration delay{};
  };
  void schedule_retry(core::TimePoint now, Backoff& b) const;
  void head_open_failed(core::TimePoint now);  // warns once, schedules the next try

  RobotDevicesParams params_;
  std::unique_ptr<hal::can::CanTransport> transport_;
  std::unique_ptr<hal::drive::DriveBus> bus_;
  std::unique_ptr<hal::gpio::CupSwitch> cup_;
  Backoff drive_backoff_;
  Backoff cup_backoff_;
  // Written by the jobs, read by the loop only between done() and release() (see DeviceOpener).
  std::unique_ptr<hal::can::CanTransport> new_transport_;
  std::unique_ptr<hal::drive::DriveBus> new_bus_;
  std::unique_ptr<hal::gpio::CupSwitch> new_cup_;
  // A dropped bus, destroyed by the next drives job (written by the loop only while no job runs).
  std::unique_ptr<hal::drive::DriveBus> dead_bus_;
  std::unique_ptr<hal::can::CanTransport> dead_transport_;
  // The jobs' own: the failure was logged once; later retries are only counted.
  bool drive_failure_logged_ = false;
  bool cup_failure_logged_ = false;
  std::uint64_t drive_opens_ = 0;
  std::uint64_t cup_opens_ = 0;
  bool cup_ok_ = false;  // the cup's status at the latest read
  hal::urg::UrgDriver laser_;
  DeviceState laser_state_ = DeviceState::kMissing;  // at the latest read
  bool laser_judged_stale_ = false;                  // the core's verdict on the latest tick written
  bool laser_missing_logged_ = false;
  bool laser_with_opener_ = false;        // the helper is opening the laser's port: hands off laser_
  hal::urg::UrgCounters laser_counters_;  // as of the latest tick the loop owned laser_
  std::uint64_t stopped_ticks_ = 0;
  // Faults and recoveries of bus instances already dropped (a reopened bus starts its counters at 0).
  std::uint64_t old_faults_ = 0;
  std::uint64_t old_recoveries_ = 0;
  std::uint64_t old_tx_ = 0;
  std::uint64_t old_rx_ = 0;

  enum class StopPhase : std::uint8_t { kIdle, kRamp, kDisable, kDone };
  StopPhase stop_phase_ = StopPhase::kIdle;
  core::TimePoint stop_started_{};
  bool drives_disabled_ = false;

  // The head is opened on the loop's thread: a few system calls, no allocation (HeadDisplay).
  hal::head::HeadDisplay head_;
  Backoff head_backoff_;
  bool head_failure_logged_ = false;
  bool head_shown_ = false;  // the frame of head_changes_ is on the chip
  std::uint32_t head_changes_ = 0;

  motion::WheelOdometry odometry_;  // survives a reopened bus: the pose holds across the gap

  // Last member: destroyed (its thread joined) first, while everything its jobs touch still exists.
  DeviceOpener opener_;
};

}  // namespace robogame::app
