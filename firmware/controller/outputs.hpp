#pragma once

#include <cstdint>

#include "firmware/core/pose2.hpp"

namespace robogame::controller {

// Why the commanded velocity was forced to zero on this tick (bit set; 0 = moving freely).
enum StopReason : std::uint32_t {
  kStopNone = 0,
  kStopLaserStale = 1U << 0,
  kStopDrivesStale = 1U << 1,
  kStopCupStale = 1U << 2,
  kStopDeviceFault = 1U << 3,
  kStopLoopOverrun = 1U << 4,
  kStopNotStarted = 1U << 5,
};

struct Outputs {
  core::Twist2 command;  // body velocity for the drives, already limited
  std::uint32_t stop_reasons = kStopNone;
};

}  // namespace robogame::controller
