#include "hal/head/head_display.hpp"

#include <fcntl.h>
#include <linux/i2c-dev.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "hal/head/ht16k33.hpp"

namespace robogame::hal::head {
namespace {
constexpr const char kUnixPrefix[] = "unix:";
}  // namespace

HeadDisplay::HeadDisplay(const HeadParams& params)
    : params_(params), unix_(params.device.rfind(kUnixPrefix, 0) == 0) {}

HeadDisplay::~HeadDisplay() {
  close();
}

void HeadDisplay::fail(const char* what, int err) {
  ++counters_.failures;
  std::snprintf(error_.data(), error_.size(), "head '%s': %s: %s", params_.device.c_str(), what,
                std::strerror(err));
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  written_ = false;
}

ssize_t HeadDisplay::put(const std::uint8_t* data, std::size_t size) const {
  // The rig's socket: no SIGPIPE when the rig went away, the error comes back instead.
  return unix_ ? ::send(fd_, data, size, MSG_NOSIGNAL | MSG_DONTWAIT) : ::write(fd_, data, size);
}

bool HeadDisplay::write_bytes(const std::uint8_t* data, std::size_t size, const char* what) {
  const ssize_t n = put(data, size);
  if (n == static_cast<ssize_t>(size)) {
    return true;
  }
  fail(what, n < 0 ? errno : EIO);  // i2c-dev writes a transaction whole or not at all
  return false;
}

bool HeadDisplay::open() {
  if (fd_ >= 0) {
    return true;
  }
  if (unix_) {
    const char* path = params_.device.c_str() + sizeof kUnixPrefix - 1;
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    const std::size_t len = std::strlen(path);
    if (len == 0 || len >= sizeof addr.sun_path) {
      fail("the socket path is empty or too long", ENAMETOOLONG);
      return false;
    }
    std::memcpy(addr.sun_path, path, len + 1);
    fd_ = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd_ < 0) {
      fail("socket(AF_UNIX, SOCK_SEQPACKET)", errno);
      return false;
    }
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
      fail("connect (is the rig running?)", errno);
      return false;
    }
  } else {
    fd_ = ::open(params_.device.c_str(), O_RDWR | O_CLOEXEC);
    if (fd_ < 0) {
      fail("open (is i2c-dev loaded and the bus enabled?)", errno);
      return false;
    }
    // EBUSY here: a kernel driver (ht16k33) is bound to the address.
    if (::ioctl(fd_, I2C_SLAVE, static_cast<unsigned long>(params_.address)) != 0) {
      fail("ioctl(I2C_SLAVE)", errno);
      return false;
    }
  }
  const std::uint8_t dimming =
      static_cast<std::uint8_t>(kCmdDimming | std::min(params_.brightness, kMaxBrightness));
  const auto blank = ram_write(face::Bitmap{});
  if (!write_bytes(&kCmdOscillatorOn, 1, "oscillator on (no chip at the address?)") ||
      !write_bytes(&dimming, 1, "dimming") || !write_bytes(blank.data(), blank.size(), "display RAM") ||
      !write_bytes(&kCmdDisplayOn, 1, "display on")) {
    return false;
  }
  error_[0] = '\0';
  ++counters_.opens;
  written_ = false;
  return true;
}

bool HeadDisplay::show(const face::Bitmap& bitmap) {
  written_ = false;
  if (fd_ < 0) {
    return false;
  }
  const auto bytes = ram_write(bitmap);
  const ssize_t n = put(bytes.data(), bytes.size());
  if (n < 0 && unix_ && (errno == EAGAIN || errno == EWOULDBLOCK)) {
    ++counters_.busy;
    return true;
  }
  if (n != static_cast<ssize_t>(bytes.size())) {
    fail("display RAM", n < 0 ? errno : EIO);
    return false;
  }
  ++counters_.frames;
  written_ = true;
  return true;
}

void HeadDisplay::close() {
  if (fd_ < 0) {
    return;
  }
  // Dark and in standby: a face frozen on the last frame would tell the people around something false.
  const auto blank = ram_write(face::Bitmap{});
  (void)put(blank.data(), blank.size());
  (void)put(&kCmdOscillatorOff, 1);
  ::close(fd_);
  fd_ = -1;
  written_ = false;
}

}  // namespace robogame::hal::head
