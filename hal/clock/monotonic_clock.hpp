#pragma once
// The host's monotonic clock, read only by hal and app; the core is handed the time as an input.

#include "firmware/core/time.hpp"

namespace robogame::hal {

// CLOCK_MONOTONIC now. Never fails on Linux.
core::TimePoint monotonic_now();

}  // namespace robogame::hal
