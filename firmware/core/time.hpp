#pragma once
// Time in the core is an input: a point on the host's monotonic clock in nanoseconds, handed in by the
// caller. MonotonicClock has no now() on purpose, so nothing in firmware/ can read a clock.

#include <chrono>
#include <cstdint>

namespace robogame::core {

struct MonotonicClock {
  using rep = std::int64_t;
  using period = std::nano;
  using duration = std::chrono::duration<rep, period>;
  using time_point = std::chrono::time_point<MonotonicClock, duration>;
  static constexpr bool is_steady = true;
};

using Duration = MonotonicClock::duration;
using TimePoint = MonotonicClock::time_point;

constexpr TimePoint time_from_ns(std::int64_t ns) {
  return TimePoint(Duration(ns));
}
constexpr std::int64_t to_ns(TimePoint t) {
  return t.time_since_epoch().count();
}
constexpr double to_seconds(Duration d) {
  return std::chrono::duration<double>(d).count();
}
// Saturates at Duration::min() and max() (inf, 1e10 s): converting a double beyond the int64 nanoseconds
// would be undefined behaviour. NaN gives zero. Callers that take seconds from a file or a command line
// still check the range, since a saturated duration added to a time point overflows in turn.
constexpr Duration from_seconds(double s) {
  constexpr double kTwoTo63 = 9223372036854775808.0;  // exact in a double; int64 ends one below it
  const double ns = s * 1e9;
  if (ns != ns) {
    return Duration::zero();
  }
  if (ns >= kTwoTo63) {
    return Duration::max();
  }
  if (ns < -kTwoTo63) {
    return Duration::min();
  }
  return Duration(static_cast<Duration::rep>(ns));
}

// How old a sample taken at `stamp` is at `now`. A sample from the future (clock mix-up) counts as age zero.
constexpr Duration age(TimePoint now, TimePoint stamp) {
  return now > stamp ? now - stamp : Duration::zero();
}

}  // namespace robogame::core
