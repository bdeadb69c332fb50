#pragma once
// A periodic timer on timerfd with absolute deadlines on CLOCK_MONOTONIC: the loop's only blocking point.
// Ticks never drift: deadline k is start + k * period, whatever each tick took.

#include <cstdint>
#include <string>

#include "firmware/core/time.hpp"

namespace robogame::hal {

class PeriodicTimer {
 public:
  PeriodicTimer() = default;
  PeriodicTimer(const PeriodicTimer&) = delete;
  PeriodicTimer& operator=(const PeriodicTimer&) = delete;
  ~PeriodicTimer();

  // Creates the timer with its first deadline one period after `start`. Returns false with `error` set when
  // the kernel refuses (no timerfd, bad period).
  bool start(core::Duration period, core::TimePoint start, std::string& error);

  // Blocks until the next deadline. Returns the number of deadlines that passed since the previous call
  // (1 normally, more when the caller overran), or 0 when interrupted by a signal or on error.
  std::uint64_t wait();

  // The deadline that the most recent wait() returned for.
  core::TimePoint last_deadline() const { return last_deadline_; }
  core::Duration period() const { return period_; }

 private:
  int fd_ = -1;
  core::Duration period_{};
  core::TimePoint last_deadline_{};
};

}  // namespace robogame::hal
