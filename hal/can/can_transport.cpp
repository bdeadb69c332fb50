#include "hal/can/can_transport.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include <fcntl.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

namespace robogame::hal::can {
namespace {

constexpr const char kUnixPrefix[] = "unix:";

bool is_unix_name(const std::string& name) {
  return name.rfind(kUnixPrefix, 0) == 0;
}

std::string system_error(const std::string& what, int err) {
  return what + ": " + std::strerror(err) + " (errno " + std::to_string(err) + ")";
}

int open_unix(const std::string& path, std::string& error) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof addr.sun_path) {
    error = "CAN 'unix:" + path + "': the socket path is empty or longer than " +
            std::to_string(sizeof addr.sun_path - 1) + " bytes";
    return -1;
  }
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    error = system_error("CAN 'unix:" + path + "': socket(AF_UNIX, SOCK_SEQPACKET)", errno);
    return -1;
  }
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    error = system_error("CAN 'unix:" + path + "': connect (is the rig running?)", errno);
    ::close(fd);
    return -1;
  }
  return fd;
}

int open_socketcan(const std::string& name, std::span<const CanFilter> filters, std::string& error) {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int err = errno;
    error = system_error("CAN '" + name + "': socket(AF_CAN, SOCK_RAW, CAN_RAW)", err);
    if (err == EAFNOSUPPORT) {
      error += ": this kernel has no SocketCAN (modules can, can_raw); the rig uses 'unix:/path' instead";
    }
    return -1;
  }
  const unsigned index = ::if_nametoindex(name.c_str());
  if (index == 0) {
    error = system_error("CAN '" + name + "': no such network interface", errno);
    ::close(fd);
    return -1;
  }
  std::vector<struct can_filter> kernel_filters;
  for (const CanFilter& f : filters) {
    kernel_filters.push_back({f.id, f.mask | CAN_EFF_FLAG | CAN_RTR_FLAG});
  }
  if (!kernel_filters.empty() &&
      ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, kernel_filters.data(),
                   static_cast<socklen_t>(kernel_filters.size() * sizeof(struct can_filter))) != 0) {
    error = system_error("CAN '" + name + "': setsockopt(CAN_RAW_FILTER)", errno);
    ::close(fd);
    return -1;
  }
  const can_err_mask_t err_mask = error_classes_of_interest();
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
    error = system_error("CAN '" + name + "': setsockopt(CAN_RAW_ERR_FILTER)", errno);
    ::close(fd);
    return -1;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    error = system_error("CAN '" + name + "': bind", errno);
    ::close(fd);
    return -1;
  }
  return fd;
}

}  // namespace

std::string log_interface_name(const std::string& interface) {
  return is_unix_name(interface) ? std::string("can0") : interface;
}

std::unique_ptr<CanTransport> CanTransport::open(const CanParams& params, std::span<const CanFilter> filters,
                                                 std::string& error) {
  const int fd = is_unix_name(params.interface)
                     ? open_unix(params.interface.substr(sizeof kUnixPrefix - 1), error)
                     : open_socketcan(params.interface, filters, error);
  if (fd < 0) {
    return nullptr;
  }
  return adopt(fd, params, filters, error);
}

std::unique_ptr<CanTransport> CanTransport::adopt(int fd, const CanParams& params,
                                                  std::span<const CanFilter> filters, std::string& error) {
  std::unique_ptr<CandumpLog> log;
  if (!params.log_path.empty()) {
    log = CandumpLog::open(params.log_path, log_interface_name(params.interface), error);
    if (!log) {
      ::close(fd);
      return nullptr;
    }
  }
  // The flags matter for adopted fds (socketpair); open() already set them.
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) != 0) {
    error = system_error("CAN '" + params.interface + "': fcntl(O_NONBLOCK)", errno);
    ::close(fd);
    return nullptr;
  }
  return std::unique_ptr<CanTransport>(new CanTransport(fd, params, filters, std::move(log)));
}

CanTransport::CanTransport(int fd, const CanParams& params, std::span<const CanFilter> filters,
                           std::unique_ptr<CandumpLog> log)
    : fd_(fd),
      max_frames_per_read_(params.max_frames_per_read),
      filters_(filters.begin(), filters.end()),
      log_(std::move(log)) {}

CanTransport::~CanTransport() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
}

bool CanTransport::accepted(std::uint32_t id) const {
  if (filters_.empty()) {
    return true;
  }
  for (const CanFilter& f : filters_) {
    if ((id & f.mask) == (f.id & f.mask)) {
      return true;
    }
  }
  return false;
}

void CanTransport::note_error(const char* what, int err) {
  std::snprintf(last_error_, sizeof last_error_, "%s: %s (errno %d)", what, std::strerror(err), err);
}

void CanTransport::update_bus_state(const struct can_frame& frame) {
  const BusState next = next_bus_state(bus_state_, frame);
  if (next != bus_state_) {
    if (next == BusState::kBusOff) {
      ++counters_.bus_off_events;
    } else if (next == BusState::kErrorPassive) {
      ++counters_.error_passive_events;
    } else if (bus_state_ == BusState::kBusOff) {
      ++counters_.restarts;
    }
    bus_state_ = next;
  }
}

IoStatus CanTransport::read(core::TimePoint now, core::IFixedVector<protocol::CanFrame>& out) {
  for (std::size_t n = 0; n < max_frames_per_read_; ++n) {
    if (out.full()) {
      ++counters_.rx_overflow;
      return IoStatus::kOk;
    }
    struct can_frame raw {};
    const ssize_t got = ::read(fd_, &raw, sizeof raw);
    if (got < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) {
        return IoStatus::kOk;
      }
      if (errno == EINTR) {
        continue;
      }
      note_error("CAN read", errno);
      return IoStatus::kError;
    }
    if (got == 0) {
      std::snprintf(last_error_, sizeof last_error_, "CAN read: the peer closed the connection");
      return IoStatus::kClosed;
    }
    if (got != static_cast<ssize_t>(sizeof raw) || raw.len > CAN_MAX_DLEN) {
      ++counters_.rx_unsupported;
      continue;
    }
    if ((raw.can_id & CAN_ERR_FLAG) != 0) {
      ++counters_.rx_error_frames;
      if (log_ && !log_->record(now, raw)) {
        ++counters_.log_dropped;
      }
      update_bus_state(raw);
      continue;
    }
    if ((raw.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) != 0) {
      ++counters_.rx_unsupported;
      continue;
    }
    if (!accepted(raw.can_id)) {
      ++counters_.rx_filtered;
      continue;
    }
    if (log_ && !log_->record(now, raw)) {
      ++counters_.log_dropped;
    }
    protocol::CanFrame f;
    f.id = raw.can_id & CAN_SFF_MASK;
    f.dlc = raw.len;
    std::memcpy(f.data.data(), raw.data, sizeof raw.data);
    (void)out.push_back(f);  // cannot fail: fullness was checked above
    ++counters_.rx_frames;
  }
  ++counters_.rx_overflow;
  return IoStatus::kOk;
}

IoStatus CanTransport::write(core::TimePoint now, const protocol::CanFrame& frame) {
  if (frame.id > protocol::kMaxStandardId || frame.dlc > 8) {
    ++counters_.tx_errors;
    std::snprintf(last_error_, sizeof last_error_, "CAN write: id 0x%X or length %u out of range",
                  static_cast<unsigned>(frame.id), static_cast<unsigned>(frame.dlc));
    return IoStatus::kError;
  }
  struct can_frame raw {};
  raw.can_id = frame.id;
  raw.len = frame.dlc;
  std::memcpy(raw.data, frame.data.data(), frame.dlc);
  return write_raw(now, raw);
}

IoStatus CanTransport::write_raw(core::TimePoint now, const struct can_frame& raw) {
  for (;;) {
    const ssize_t put = ::send(fd_, &raw, sizeof raw, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (put == static_cast<ssize_t>(sizeof raw)) {
      break;
    }
    if (put < 0 && errno == EINTR) {
      continue;
    }
    if (put < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS)) {
      ++counters_.tx_dropped;
      return IoStatus::kWouldBlock;
    }
    ++counters_.tx_errors;
    if (put < 0 && (errno == EPIPE || errno == ECONNRESET)) {
      note_error("CAN write", errno);
      return IoStatus::kClosed;
    }
    if (put < 0) {
      note_error("CAN write", errno);
    } else {
      std::snprintf(last_error_, sizeof last_error_, "CAN write: short write of %zd bytes", put);
    }
    return IoStatus::kError;
  }
  ++counters_.tx_frames;
  if (log_ && !log_->record(now, raw)) {
    ++counters_.log_dropped;
  }
  return IoStatus::kOk;
}

CanCounters CanTransport::counters() const {
  return counters_;
}

bool CanTransport::flush_log() {
  return log_ ? log_->flush() : true;
}

}  // namespace robogame::hal::can
