#pragma once
// The lifecycle every supervised device adapter (laser, drives, cup switch) follows, after ros2_control's
// hardware interfaces:
//
//   unconfigured --configure (helper thread)--> inactive --activate--> active --deactivate--> inactive
//        ^                                                                |
//        +---------------- cleanup (helper thread) <----- read/write say kLost
//
// configure() and cleanup() run on the DeviceSupervisor's one helper thread (they may allocate and make
// blocking system calls); everything else runs on the loop thread and must neither block nor allocate.
// While a device is not active the loop does not touch the objects configure() makes; the supervisor
// fills the device's inputs with fill_absent() instead, so the core sees it as not ok and stops.

#include <cstdint>

#include "firmware/controller/inputs.hpp"
#include "firmware/controller/outputs.hpp"
#include "firmware/core/time.hpp"

namespace robogame::app {

// What one read() or write() saw.
enum class DeviceReturn : std::uint8_t {
  kOk,     // working (whether its samples are too old is still the core's judgement)
  kFault,  // connected, but not delivering good data (bringing up, a fault it detected, judged stale)
  kLost,   // gone (unplugged, the peer hung up, the port closed): reconfigured with back-off
};

class LifecycleDevice {
 public:
  virtual ~LifecycleDevice() = default;

  // A short lower-case name for the log ("drives"). Never fails.
  virtual const char* name() const = 0;

  // Helper thread. Makes what the device needs (opens the port or socket, builds the state machines).
  // Returns true when done; false after logging one error line that names the configuration key to check
  // (the first failure of an outage only: `log_failure` is false on the retries).
  virtual bool configure(core::TimePoint now, bool log_failure) = 0;
  // Helper thread (or the owner's, once the helper has stopped). Releases what configure() made, a lost
  // device's leftovers included; a no-op when there is nothing. Never fails.
  virtual void cleanup() = 0;

  // Loop thread, right after a successful configure(). Returns false when the device cannot start (it is
  // then cleaned up and configured again after the back-off). Never blocks.
  virtual bool activate(core::TimePoint now) = 0;
  // Loop thread, every tick while active: takes in what arrived and fills the device's part of `in`.
  virtual DeviceReturn read(core::TimePoint now, controller::Inputs& in) = 0;
  // Loop thread, every tick while active: sends the device's part of `out`.
  virtual DeviceReturn write(core::TimePoint now, const controller::Outputs& out) = 0;
  // Loop thread, once per period at the orderly stop. Returns true when the device has stopped (the
  // drives need a few periods); never fails.
  virtual bool deactivate(core::TimePoint now) = 0;
  // Loop thread, every tick while not active: the device's part of `in` as absent (status not ok). Never
  // fails.
  virtual void fill_absent(controller::Inputs& in) const = 0;
};

}  // namespace robogame::app
