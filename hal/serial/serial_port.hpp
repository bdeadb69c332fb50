#pragma once
// A serial port opened through libserialport: by name (symlinks such as /dev/serial/by-id/... are resolved
// first, since libserialport 0.1.1 looks the name up under /sys/class/tty), raw 8N1 without flow control.
// Reads never wait: one read(2) returns what the kernel has. libserialport does not report a hang-up (its
// reads return 0 bytes forever), so wait() and classify() look at the handle's poll() events instead.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

struct sp_port;

namespace robogame::hal::serial {

enum class SerialStatus : std::uint8_t {
  kOk,
  kNotFound,      // the name does not resolve to a device (unplugged)
  kOpenFailed,    // the device exists but could not be opened
  kConfigFailed,  // baud rate or framing refused
  kNotOpen,
  kIoError,     // read or write failed (the device is gone or broken)
  kWouldBlock,  // the kernel took only part of a write
};

enum class WaitResult : std::uint8_t {
  kReadable,
  kTimeout,
  kHangup,  // POLLHUP, POLLERR or POLLNVAL: the far end is gone
};

class SerialPort {
 public:
  SerialPort() = default;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  ~SerialPort();

  // Opens `device` at `baud`, 8N1, no flow control. Returns kOk, or kNotFound / kOpenFailed / kConfigFailed
  // (the port is then closed; last_error() says why).
  SerialStatus open(const std::string& device, int baud);
  // Closes the port (nothing when not open).
  void close();
  bool is_open() const { return port_ != nullptr; }
  // The file descriptor to poll(), or -1 when closed.
  int fd() const { return fd_; }

  struct ReadResult {
    SerialStatus status = SerialStatus::kOk;
    std::size_t bytes = 0;
  };
  // One non-blocking read(2) of up to buf.size() bytes on the port's handle. Returns the bytes read (0 when
  // none are waiting), or kNotOpen / kIoError.
  ReadResult read_available(std::span<std::uint8_t> buf);
  // Writes all of `bytes` without waiting. Returns kOk, kWouldBlock (partial write, the rest is dropped),
  // kNotOpen or kIoError.
  SerialStatus write(std::span<const char> bytes);
  // Waits at most timeout_ms (0: just look) for input or a hang-up. Returns kReadable, kTimeout or kHangup
  // (also when the port is not open).
  WaitResult wait(int timeout_ms);
  // Classifies poll() events of fd(). Returns kHangup for POLLHUP/POLLERR/POLLNVAL, kReadable for POLLIN,
  // else kTimeout.
  static WaitResult classify(short revents);

  // The reason of the last failure (static text or libserialport's message).
  const std::string& last_error() const { return last_error_; }
  // System calls made by this object (poll, read, write; opening is counted as one).
  std::uint64_t syscalls() const { return syscalls_; }

 private:
  sp_port* port_ = nullptr;
  int fd_ = -1;
  std::string last_error_;
  std::uint64_t syscalls_ = 0;
};

}  // namespace robogame::hal::serial
