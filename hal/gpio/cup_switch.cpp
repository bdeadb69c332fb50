#include "hal/gpio/cup_switch.hpp"

#include <gpiod.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include <fcntl.h>
#include <unistd.h>

namespace robogame::hal::gpio {
namespace {

constexpr const char kFifoPrefix[] = "fifo:";

bool all_digits(const std::string& s) {
  if (s.empty()) {
    return false;
  }
  for (char c : s) {
    if (!std::isdigit(static_cast<unsigned char>(c))) {
      return false;
    }
  }
  return true;
}

bool set_nonblocking(int fd) {
  const int flags = ::fcntl(fd, F_GETFL);
  return flags >= 0 && ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) == 0;
}

int request_flags(const CupSwitchParams& p) {
  int flags = p.active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0;
  switch (p.bias) {
    case Bias::kDisable:
      flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_DISABLE;
      break;
    case Bias::kPullUp:
      flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_UP;
      break;
    case Bias::kPullDown:
      flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_DOWN;
      break;
    case Bias::kAsIs:
      break;
  }
  return flags;
}

}  // namespace

CupSwitch::CupSwitch(const CupSwitchParams& params, int fd, gpiod_chip* chip, gpiod_line* line)
    : params_(params), fd_(fd), chip_(chip), line_(line), monitor_(params.monitor) {}

CupSwitch::~CupSwitch() {
  if (line_ != nullptr) {
    gpiod_line_release(line_);  // closes the event fd too
  } else if (fd_ >= 0) {
    ::close(fd_);
  }
  if (chip_ != nullptr) {
    gpiod_chip_close(chip_);
  }
}

std::unique_ptr<CupSwitch> CupSwitch::from_event_fd(core::TimePoint now, int fd,
                                                    const CupSwitchParams& params, std::string& error) {
  if (!set_nonblocking(fd)) {
    error = std::string("cup switch: cannot make the event fd non-blocking: ") + std::strerror(errno);
    ::close(fd);
    return nullptr;
  }
  auto sw = std::unique_ptr<CupSwitch>(new CupSwitch(params, fd, nullptr, nullptr));
  sw->edge_level_ = params.rig_initial_active;
  sw->monitor_.start(now, params.rig_initial_active);
  sw->last_good_poll_ = now;
  return sw;
}

std::unique_ptr<CupSwitch> CupSwitch::open(core::TimePoint now, const CupSwitchParams& params,
                                           std::string& error) {
  if (params.source.rfind(kFifoPrefix, 0) == 0) {
    const std::string path = params.source.substr(sizeof kFifoPrefix - 1);
    // O_RDWR keeps the FIFO open (no end-of-file) while the rig restarts its writer.
    const int fd = ::open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
      error = "cup switch: cannot open the rig's FIFO '" + path + "': " + std::strerror(errno);
      return nullptr;
    }
    return from_event_fd(now, fd, params, error);
  }
  if (params.source != "gpio") {
    error = "cup switch: unknown source '" + params.source + "' (expected \"gpio\" or \"fifo:/path\")";
    return nullptr;
  }
  gpiod_chip* chip = gpiod_chip_open_lookup(params.chip.c_str());
  if (chip == nullptr) {
    error = "cup switch: cannot open GPIO chip '" + params.chip + "': " + std::strerror(errno);
    return nullptr;
  }
  gpiod_line* line =
      all_digits(params.line) && params.line.size() < 6
          ? gpiod_chip_get_line(chip, static_cast<unsigned>(std::strtoul(params.line.c_str(), nullptr, 10)))
          : gpiod_chip_find_line(chip, params.line.c_str());
  if (line == nullptr) {
    error = "cup switch: no line '" + params.line + "' on GPIO chip '" + params.chip +
            "': " + std::strerror(errno);
    gpiod_chip_close(chip);
    return nullptr;
  }
  if (gpiod_line_request_both_edges_events_flags(line, "robogame-cup", request_flags(params)) != 0) {
    error = "cup switch: cannot request edge events on line '" + params.line + "' of '" + params.chip +
            "' (in use, or bias not supported?): " + std::strerror(errno);
    gpiod_chip_close(chip);
    return nullptr;
  }
  const int fd = gpiod_line_event_get_fd(line);
  if (fd < 0 || !set_nonblocking(fd)) {
    error = "cup switch: no usable event fd for line '" + params.line + "': " + std::strerror(errno);
    gpiod_line_release(line);
    gpiod_chip_close(chip);
    return nullptr;
  }
  const int value = gpiod_line_get_value(line);
  if (value < 0) {
    error = "cup switch: cannot read line '" + params.line + "': " + std::strerror(errno);
    gpiod_line_release(line);
    gpiod_chip_close(chip);
    return nullptr;
  }
  auto sw = std::unique_ptr<CupSwitch>(new CupSwitch(params, fd, chip, line));
  sw->monitor_.start(now, value == 1);
  sw->last_good_poll_ = now;
  return sw;
}

bool CupSwitch::read_level(bool& level) {
  if (line_ == nullptr) {
    level = edge_level_;
    return true;
  }
  const int value = gpiod_line_get_value(line_);
  if (value < 0) {
    ++counters_.level_errors;
    return false;
  }
  level = value == 1;
  return true;
}

void CupSwitch::poll(core::TimePoint now) {
  bool ok = true;
  for (unsigned n = 0; n < params_.max_events_per_poll; ++n) {
    gpiod_line_event event{};
    if (gpiod_line_event_read_fd(fd_, &event) != 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK) {
        ++counters_.read_errors;
        ok = false;
      }
      break;
    }
    ++counters_.events;
    core::TimePoint at =
        core::time_from_ns(static_cast<std::int64_t>(event.ts.tv_sec) * 1'000'000'000 + event.ts.tv_nsec);
    if (at > now) {
      ++counters_.future_stamps;
      at = now;
    }
    edge_level_ = event.event_type == GPIOD_LINE_EVENT_RISING_EDGE;
    monitor_.edge(at);
  }
  bool level = monitor_.level();
  if (!read_level(level)) {
    ok = false;
  }
  monitor_.update(now, level);
  source_ok_ = ok;
  if (ok) {
    last_good_poll_ = now;
  }
}

core::DeviceStatus CupSwitch::status(core::TimePoint now) const {
  core::DeviceStatus s;
  s.ok = source_ok_ && !monitor_.flapping() && !monitor_.stuck(now);
  s.stamp = last_good_poll_;
  return s;
}

}  // namespace robogame::hal::gpio
