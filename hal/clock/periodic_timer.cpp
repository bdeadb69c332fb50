#include "hal/clock/periodic_timer.hpp"

#include <sys/timerfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include "hal/clock/monotonic_clock.hpp"

namespace robogame::hal {
namespace {

timespec to_timespec(std::int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(ns % 1'000'000'000);
  return ts;
}

}  // namespace

core::TimePoint monotonic_now() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return core::time_from_ns(static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec);
}

PeriodicTimer::~PeriodicTimer() {
  if (fd_ >= 0) {
    close(fd_);
  }
}

bool PeriodicTimer::start(core::Duration period, core::TimePoint start, std::string& error) {
  if (period <= core::Duration::zero()) {
    error = "timer period must be positive";
    return false;
  }
  if (fd_ < 0) {
    fd_ = timerfd_create(CLOCK_MONOTONIC, TFD_CLOEXEC);
    if (fd_ < 0) {
      error = std::string("timerfd_create: ") + std::strerror(errno);
      return false;
    }
  }
  period_ = period;
  last_deadline_ = start;
  itimerspec spec{};
  spec.it_value = to_timespec(core::to_ns(start + period));
  spec.it_interval = to_timespec(period.count());
  if (timerfd_settime(fd_, TFD_TIMER_ABSTIME, &spec, nullptr) != 0) {
    error = std::string("timerfd_settime: ") + std::strerror(errno);
    return false;
  }
  return true;
}

std::uint64_t PeriodicTimer::wait() {
  std::uint64_t expirations = 0;
  const ssize_t n = read(fd_, &expirations, sizeof expirations);
  if (n != static_cast<ssize_t>(sizeof expirations)) {
    return 0;
  }
  last_deadline_ += period_ * static_cast<std::int64_t>(expirations);
  return expirations;
}

}  // namespace robogame::hal
