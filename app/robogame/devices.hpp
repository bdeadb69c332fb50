#pragma once
// Everything the loop reads from and writes to, as one set: the robot's real devices, or a built-in world.
// read() and write() are called once per tick on the loop thread; they must not block or allocate.

#include "firmware/controller/inputs.hpp"
#include "firmware/controller/outputs.hpp"

namespace robogame::app {

class Devices {
 public:
  virtual ~Devices() = default;
  // Fills the device parts of `in` (everything but `now`) with what arrived since the last tick.
  virtual void read(core::TimePoint now, controller::Inputs& in) = 0;
  // Sends the tick's outputs (drive setpoints) to the devices.
  virtual void write(core::TimePoint now, const controller::Outputs& out) = 0;
  // Logs one line with the devices' states and counters (called with the loop's health line; the log is
  // asynchronous). The default logs nothing.
  virtual void log_health() const {}
};

}  // namespace robogame::app
