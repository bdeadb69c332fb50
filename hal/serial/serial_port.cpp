#include "hal/serial/serial_port.hpp"

#include <fcntl.h>
#include <libserialport.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>

namespace robogame::hal::serial {
namespace {

std::string sp_error_text(const char* what) {
  char* msg = sp_last_error_message();
  std::string text = std::string(what) + ": " + (msg != nullptr ? msg : "unknown error");
  sp_free_error_message(msg);
  return text;
}

}  // namespace

SerialPort::~SerialPort() {
  close();
}

SerialStatus SerialPort::open(const std::string& device, int baud) {
  close();
  ++syscalls_;
  char resolved[PATH_MAX];
  if (realpath(device.c_str(), resolved) == nullptr) {
    last_error_ = "no such device: " + device;
    return SerialStatus::kNotFound;
  }
  if (sp_get_port_by_name(resolved, &port_) != SP_OK) {
    last_error_ = sp_error_text("sp_get_port_by_name");
    port_ = nullptr;
    return SerialStatus::kNotFound;
  }
  if (sp_open(port_, SP_MODE_READ_WRITE) != SP_OK) {
    last_error_ = sp_error_text("sp_open");
    sp_free_port(port_);
    port_ = nullptr;
    return SerialStatus::kOpenFailed;
  }
  const bool configured = sp_set_baudrate(port_, baud) == SP_OK && sp_set_bits(port_, 8) == SP_OK &&
                          sp_set_parity(port_, SP_PARITY_NONE) == SP_OK &&
                          sp_set_stopbits(port_, 1) == SP_OK &&
                          sp_set_flowcontrol(port_, SP_FLOWCONTROL_NONE) == SP_OK;
  if (!configured) {
    last_error_ = sp_error_text("port settings");
    close();
    return SerialStatus::kConfigFailed;
  }
  int handle = -1;
  if (sp_get_port_handle(port_, &handle) != SP_OK) {
    last_error_ = sp_error_text("sp_get_port_handle");
    close();
    return SerialStatus::kOpenFailed;
  }
  // Reads go straight to the handle and must never wait (libserialport opens it non-blocking; make sure).
  const int flags = ::fcntl(handle, F_GETFL);
  if (flags < 0 || ::fcntl(handle, F_SETFL, flags | O_NONBLOCK) != 0) {
    last_error_ = std::string("fcntl O_NONBLOCK: ") + std::strerror(errno);
    close();
    return SerialStatus::kOpenFailed;
  }
  fd_ = handle;
  last_error_.clear();
  return SerialStatus::kOk;
}

void SerialPort::close() {
  if (port_ != nullptr) {
    sp_close(port_);
    sp_free_port(port_);
    port_ = nullptr;
  }
  fd_ = -1;
}

SerialPort::ReadResult SerialPort::read_available(std::span<std::uint8_t> buf) {
  if (port_ == nullptr) {
    return {SerialStatus::kNotOpen, 0};
  }
  // read(2) on the port's handle rather than sp_nonblocking_read: libserialport 0.1.1 looks up its debug
  // environment variable on every call, which costs more than the whole decode of a scan.
  ++syscalls_;
  const ssize_t r = ::read(fd_, buf.data(), buf.size());
  if (r < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
      return {SerialStatus::kOk, 0};
    }
    last_error_ = std::string("read: ") + std::strerror(errno);
    return {SerialStatus::kIoError, 0};
  }
  return {SerialStatus::kOk, static_cast<std::size_t>(r)};
}

SerialStatus SerialPort::write(std::span<const char> bytes) {
  if (port_ == nullptr) {
    return SerialStatus::kNotOpen;
  }
  ++syscalls_;
  const sp_return r = sp_nonblocking_write(port_, bytes.data(), bytes.size());
  if (r < 0) {
    last_error_ = sp_error_text("write");
    return SerialStatus::kIoError;
  }
  return static_cast<std::size_t>(r) == bytes.size() ? SerialStatus::kOk : SerialStatus::kWouldBlock;
}

WaitResult SerialPort::wait(int timeout_ms) {
  if (fd_ < 0) {
    return WaitResult::kHangup;
  }
  pollfd p{fd_, POLLIN, 0};
  ++syscalls_;
  const int n = ::poll(&p, 1, timeout_ms);
  if (n <= 0) {
    return WaitResult::kTimeout;  // EINTR counts as a timeout: the caller comes back
  }
  return classify(p.revents);
}

WaitResult SerialPort::classify(short revents) {
  if ((revents & (POLLHUP | POLLERR | POLLNVAL)) != 0) {
    return WaitResult::kHangup;
  }
  if ((revents & POLLIN) != 0) {
    return WaitResult::kReadable;
  }
  return WaitResult::kTimeout;
}

}  // namespace robogame::hal::serial
