#include "app/robogame-rig/emulators/head/emulated_head.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

namespace robogame::rig {

using namespace hal::head;

namespace {

// A listening SOCK_SEQPACKET socket at `path` (a stale file replaced), or -1 with `error` set.
int open_listener(const std::string& path, std::string& error) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof addr.sun_path) {
    error = "emulated head: socket path '" + path + "' is empty or too long";
    return -1;
  }
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    error = std::string("emulated head: socket: ") + std::strerror(errno);
    return -1;
  }
  ::unlink(path.c_str());
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0 || ::listen(fd, 1) != 0) {
    error = "emulated head: bind/listen on '" + path + "': " + std::strerror(errno);
    ::close(fd);
    return -1;
  }
  return fd;
}

}  // namespace

std::unique_ptr<EmulatedHead> EmulatedHead::listen(const std::string& path, std::string& error) {
  const int fd = open_listener(path, error);
  if (fd < 0) {
    return nullptr;
  }
  return std::unique_ptr<EmulatedHead>(new EmulatedHead(fd, path));
}

EmulatedHead::~EmulatedHead() {
  if (client_fd_ >= 0) {
    ::close(client_fd_);
  }
  if (listen_fd_ >= 0) {
    ::close(listen_fd_);
    ::unlink(path_.c_str());
  }
}

void EmulatedHead::set_unplugged(bool unplugged) {
  if (unplugged == unplugged_) {
    return;
  }
  unplugged_ = unplugged;
  if (unplugged) {
    // Gone: the connection drops and nobody can connect (as a chip that no longer answers its address).
    if (client_fd_ >= 0) {
      ::close(client_fd_);
      client_fd_ = -1;
    }
    ::close(listen_fd_);
    ::unlink(path_.c_str());
    listen_fd_ = -1;
    registers_ = Ht16k33Registers{};  // power gone: the chip starts from reset when it is back
  } else {
    std::string error;
    listen_fd_ = open_listener(path_, error);  // a failure leaves it unplugged (-1): step() then waits
  }
}

void EmulatedHead::transaction(const std::uint8_t* data, std::size_t size) {
  ++counters_.transactions;
  if (size == 0) {
    return;
  }
  const std::uint8_t cmd = data[0];
  if (cmd <= 0x0F) {
    // Display data address pointer, then data bytes; the pointer wraps within the 16 bytes.
    if (size > 1) {
      ++counters_.ram_writes;
      for (std::size_t i = 1; i < size; ++i) {
        registers_.ram[(cmd + i - 1) % kRamBytes] = data[i];
      }
    }
  } else if ((cmd & 0xF0) == 0x20) {
    registers_.oscillator_on = (cmd & 0x01) != 0;
  } else if ((cmd & 0xF0) == 0x80) {
    registers_.display_on = (cmd & 0x01) != 0;
    registers_.blink = static_cast<std::uint8_t>((cmd >> 1) & 0x03);
  } else if ((cmd & 0xF0) == 0xE0) {
    registers_.dimming = static_cast<std::uint8_t>(cmd & 0x0F);
  } else {
    ++counters_.unknown;
  }
}

void EmulatedHead::step() {
  if (client_fd_ < 0 && listen_fd_ >= 0) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd >= 0) {
      client_fd_ = fd;
      ++counters_.masters;
    }
  }
  if (client_fd_ < 0) {
    return;
  }
  std::array<std::uint8_t, 64> buf{};
  for (int n = 0; n < 256; ++n) {
    const ssize_t got = ::recv(client_fd_, buf.data(), buf.size(), MSG_DONTWAIT);
    if (got > 0) {
      transaction(buf.data(), static_cast<std::size_t>(got));
      continue;
    }
    if (got == 0 || (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
      ::close(client_fd_);  // the master went away; wait for the next
      client_fd_ = -1;
    }
    break;
  }
}

face::Bitmap EmulatedHead::shown() const {
  if (!registers_.oscillator_on || !registers_.display_on) {
    return face::Bitmap{};
  }
  return bitmap_from_ram(registers_.ram);
}

bool ExpressionDecoder::update(const face::Bitmap& shown) {
  std::uint8_t e = face::kNoExpression;
  if (expression_ != face::kNoExpression) {
    const face::FaceExpression& x = table_.expressions[expression_];
    for (std::uint8_t k = 0; k < x.frame_count; ++k) {
      if (x.frames[k].bitmap == shown) {
        return false;
      }
    }
  }
  std::uint8_t frame = 0;
  if (!face::find_frame(table_, shown, e, frame)) {
    e = face::kNoExpression;
  }
  if (e == expression_) {
    return false;
  }
  expression_ = e;
  return true;
}

}  // namespace robogame::rig
