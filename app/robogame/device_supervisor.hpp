#pragma once
// Owns the lifecycle of every supervised device (device_lifecycle.hpp) with one back-off policy and one
// helper thread (DeviceOpener) for all of them:
//
// - A device that is not active reads as absent (fill_absent: status not ok), so the core stops the robot.
// - Unconfigured, it is configured on the helper once its back-off has passed; the loop takes the result on
//   a later tick and activates it there. A failed configure or activate doubles the device's wait, from
//   reopen_min up to reopen_max; a device that becomes active starts again from reopen_min.
// - A read or write that says kLost ends the device's activity on that same tick (its inputs absent on
//   that tick); its leftovers are cleaned up on the helper just before the next configure.
// - The orderly stop deactivates the active devices one after the other, in the order they were added.
//
// The loop's calls (read, write, deactivate_step, state) never block or allocate: a job hand-over is two
// atomic stores, and while a job runs the loop does not touch the device.

#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>

#include "app/robogame/device_lifecycle.hpp"
#include "app/robogame/device_opener.hpp"
#include "firmware/core/time.hpp"

namespace robogame::app {

// The one reopen policy: a wait that doubles from `min` up to `max` after each failure and starts again
// from `min` after a success.
class Backoff {
 public:
  Backoff() = default;
  Backoff(core::Duration min, core::Duration max) : min_(min), max_(max) {}
  // A failure at `now`: the next try is due after the (doubled) wait. Never fails.
  void failed(core::TimePoint now) {
    delay_ = delay_ == core::Duration::zero() ? min_ : std::min(delay_ * 2, max_);
    next_ = now + delay_;
  }
  void succeeded() { delay_ = core::Duration::zero(); }
  bool due(core::TimePoint now) const { return now >= next_; }
  core::Duration delay() const { return delay_; }

 private:
  core::Duration min_{};
  core::Duration max_{};
  core::Duration delay_{};
  core::TimePoint next_{};
};

enum class DeviceState : std::uint8_t {
  kMissing,  // not active (never opened, lost, or being opened); retried with back-off
  kFault,    // active, but its latest read or write said kFault
  kOk,
};

// Returns "missing", "fault" or "ok". Never fails.
const char* device_state_name(DeviceState state);

struct SupervisorParams {
  // [devices] reopen_initial_s, reopen_max_s.
  core::Duration reopen_min = core::from_seconds(0.1);
  core::Duration reopen_max = core::from_seconds(1.0);
};

class DeviceSupervisor {
 public:
  static constexpr std::size_t kMaxDevices = DeviceOpener::kJobCount;

  explicit DeviceSupervisor(const SupervisorParams& params) : params_(params) {}
  // Stops the helper (a running configure finishes first), then cleans up every device on this thread.
  ~DeviceSupervisor();
  DeviceSupervisor(const DeviceSupervisor&) = delete;
  DeviceSupervisor& operator=(const DeviceSupervisor&) = delete;

  // Start-up, before start(): supervises `device`, which must outlive the supervisor. Devices are read,
  // written and deactivated in the order they were added (index 0, 1, ...). Returns true; false (nothing
  // added) when kMaxDevices are already there.
  bool add(LifecycleDevice& device);
  // Start-up: configures every device on the caller's thread and activates it, then starts the helper
  // thread. Returns true when all are active; the others are retried from read() with back-off.
  bool start(core::TimePoint now);

  // Loop thread, once per tick: hands finished configures over (activate), asks for the ones due, reads
  // every active device and fills the absent ones. Never fails.
  void read(core::TimePoint now, controller::Inputs& in);
  // Loop thread, once per tick after read(): writes every active device. Never fails.
  void write(core::TimePoint now, const controller::Outputs& out);
  // Loop thread, once per period after the loop has ended: deactivates the active devices in order, one
  // step of the current one per call (the next starts in the same call once one is done). Returns true
  // when none is active any more. Never fails.
  bool deactivate_step(core::TimePoint now);

  // The device at `index` (< count()). Never fail.
  std::size_t count() const { return count_; }
  DeviceState state(std::size_t index) const;
  bool active(std::size_t index) const { return entries_[index].phase == Phase::kActive; }
  // Times the device became active, and times it was lost while active.
  std::uint64_t activations(std::size_t index) const { return entries_[index].activations; }
  std::uint64_t losses(std::size_t index) const { return entries_[index].losses; }

  // For tests with a synthetic clock: waits (at most `timeout`) until the helper has run every requested
  // configure. Returns true when it has.
  bool wait_until_settled(std::chrono::milliseconds timeout) const {
    return opener_.wait_until_settled(timeout);
  }
  // Configure jobs the helper has run so far. Never fails.
  std::uint64_t jobs_run() const { return opener_.jobs_run(); }

 private:
  enum class Phase : std::uint8_t {
    kUnconfigured,  // waiting for its back-off, then a configure on the helper
    kConfiguring,   // the helper owns the device until done() and release()
    kActive,
    kInactive,  // deactivated by the orderly stop
  };
  struct Entry {
    LifecycleDevice* device = nullptr;
    Phase phase = Phase::kUnconfigured;
    DeviceReturn last = DeviceReturn::kLost;  // the worst of the latest tick's read and write
    Backoff backoff;
    std::uint64_t activations = 0;
    std::uint64_t losses = 0;
    // Written by the configure job, read by the loop only after done() (or while no job runs).
    bool configured = false;
    bool failure_logged = false;  // the outage was logged: retries are quiet until the device is back
  };

  // Helper thread (the caller's at start()): cleanup, then configure.
  void configure_job(std::size_t index, core::TimePoint now);
  // Loop thread: activate after a successful configure, else back off.
  void take_configured(Entry& entry, core::TimePoint now);
  void lost(Entry& entry, core::TimePoint now, controller::Inputs* in);

  SupervisorParams params_;
  std::array<Entry, kMaxDevices> entries_{};
  std::size_t count_ = 0;
  // Last member: stopped explicitly by the destructor before any device is cleaned up.
  DeviceOpener opener_;
};

}  // namespace robogame::app
