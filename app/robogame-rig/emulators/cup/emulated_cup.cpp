#include "app/robogame-rig/emulators/cup/emulated_cup.hpp"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <linux/gpio.h>
#include <sys/stat.h>
#include <unistd.h>

namespace robogame::rig {

std::unique_ptr<EmulatedCupSwitch> EmulatedCupSwitch::create_fifo(const std::string& path,
                                                                  const EmulatedCupParams& params,
                                                                  std::string& error) {
  if (::mkfifo(path.c_str(), 0660) != 0 && errno != EEXIST) {
    error = "emulated cup: mkfifo '" + path + "': " + std::strerror(errno);
    return nullptr;
  }
  // O_RDWR: opening does not wait for a reader, and writes never see EPIPE while the service restarts.
  const int fd = ::open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    error = "emulated cup: open '" + path + "': " + std::strerror(errno);
    return nullptr;
  }
  return std::make_unique<EmulatedCupSwitch>(fd, params);
}

EmulatedCupSwitch::EmulatedCupSwitch(int fd, const EmulatedCupParams& params)
    : fd_(fd), params_(params), rng_(params.seed == 0 ? 1 : params.seed) {}

EmulatedCupSwitch::~EmulatedCupSwitch() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
}

core::Duration EmulatedCupSwitch::next_gap(core::Duration span) {
  // xorshift32: repeatable bounce timing without a library generator's state size.
  rng_ ^= rng_ << 13;
  rng_ ^= rng_ >> 17;
  rng_ ^= rng_ << 5;
  const auto n = static_cast<std::int64_t>(rng_ % 1000);
  return core::Duration(span.count() * (n + 1) / 1000);
}

void EmulatedCupSwitch::schedule(core::TimePoint now, bool level) {
  if (level == scheduled_) {
    return;
  }
  // 2 * reversals + 1 edges spread over bounce_span: toward, back, toward, ..., toward.
  const unsigned edges = 2 * params_.bounce_reversals + 1;
  const core::Duration slot = params_.bounce_span / static_cast<std::int64_t>(edges);
  core::TimePoint t = now;
  bool l = level;
  for (unsigned i = 0; i < edges; ++i) {
    queue_.push_back({t, l});
    l = !l;
    t += i + 1 < edges ? next_gap(slot) : core::Duration::zero();
  }
  scheduled_ = level;
}

void EmulatedCupSwitch::set_ball_in_cup(core::TimePoint now, bool in_cup) {
  if (!stuck_) {
    schedule(now, in_cup);
  }
}

void EmulatedCupSwitch::start_flapping(core::TimePoint now, core::Duration period) {
  flap_period_ = period;
  next_flap_ = now;
}

bool EmulatedCupSwitch::step(core::TimePoint now) {
  if (flap_period_ > core::Duration::zero()) {
    while (next_flap_ <= now) {
      queue_.push_back({next_flap_, !scheduled_});
      scheduled_ = !scheduled_;
      next_flap_ += flap_period_;
    }
  }
  bool ok = true;
  while (!queue_.empty() && queue_.front().at <= now) {
    const Edge e = queue_.front();
    queue_.pop_front();
    if (e.level == level_) {
      continue;  // not an edge
    }
    level_ = e.level;  // the contact moved whether or not the record gets through
    if (!write_record(e.at, e.level)) {
      ok = false;  // lost, like an overflowing kernel event queue
      continue;
    }
    ++edges_written_;
  }
  return ok;
}

bool EmulatedCupSwitch::write_record(core::TimePoint at, bool level) {
  gpioevent_data record{};
  record.timestamp = static_cast<std::uint64_t>(core::to_ns(at));
  record.id = level ? GPIOEVENT_EVENT_RISING_EDGE : GPIOEVENT_EVENT_FALLING_EDGE;
  return ::write(fd_, &record, sizeof record) == static_cast<ssize_t>(sizeof record);
}

bool EmulatedCupSwitch::reassert(core::TimePoint now) {
  return write_record(now, level_);
}

}  // namespace robogame::rig
