#pragma once
// The host's wall clock (UTC), for the stored rows' wall times only: it may jump (NTP, RTC), so nothing is
// timed with it.

#include <cstdint>

namespace robogame::hal {

// CLOCK_REALTIME now, in nanoseconds since the Unix epoch. Never fails on Linux.
std::int64_t wall_clock_ns();

}  // namespace robogame::hal
