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
constexpr Duration from_seconds(double s) {
  return std::chrono::duration_cast<Duration>(std::chrono::duration<double>(s));
}

// How old a sample taken at `stamp` is at `now`. A sample from the future (clock mix-up) counts as age zero.
constexpr Duration age(TimePoint now, TimePoint stamp) {
  return now > stamp ? now - stamp : Duration::zero();
}

}  // namespace robogame::core
