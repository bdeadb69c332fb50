#include "hal/systemd/service_notifier.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace robogame::hal {

ServiceNotifier::~ServiceNotifier() {
  if (fd_ >= 0) {
    close(fd_);
  }
}

bool ServiceNotifier::open_from_environment(std::string& error) {
  const char* socket_path = std::getenv("NOTIFY_SOCKET");
  core::Duration watchdog{};
  const char* usec = std::getenv("WATCHDOG_USEC");
  const char* pid = std::getenv("WATCHDOG_PID");
  const bool watchdog_is_ours =
      pid == nullptr || std::strtol(pid, nullptr, 10) == static_cast<long>(getpid());
  if (usec != nullptr && watchdog_is_ours) {
    const long long us = std::strtoll(usec, nullptr, 10);
    if (us > 0) {
      watchdog = std::chrono::microseconds(us);
    }
  }
  return open(socket_path != nullptr ? socket_path : "", watchdog, error);
}

bool ServiceNotifier::open(std::string_view socket_path, core::Duration watchdog_interval,
                           std::string& error) {
  if (socket_path.empty()) {
    return true;
  }
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (socket_path.size() >= sizeof addr.sun_path || (socket_path[0] != '/' && socket_path[0] != '@')) {
    error = "NOTIFY_SOCKET is not a usable socket path: " + std::string(socket_path);
    return false;
  }
  std::memcpy(addr.sun_path, socket_path.data(), socket_path.size());
  if (addr.sun_path[0] == '@') {
    addr.sun_path[0] = '\0';  // abstract namespace
  }
  const auto len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + socket_path.size());
  fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd_ < 0 || connect(fd_, reinterpret_cast<const sockaddr*>(&addr), len) != 0) {
    error = "cannot connect to NOTIFY_SOCKET " + std::string(socket_path) + ": " + std::strerror(errno);
    if (fd_ >= 0) {
      close(fd_);
      fd_ = -1;
    }
    return false;
  }
  ping_interval_ = watchdog_interval / 2;
  return true;
}

bool ServiceNotifier::send(std::string_view message) {
  if (fd_ < 0) {
    return true;
  }
  return ::send(fd_, message.data(), message.size(), MSG_DONTWAIT | MSG_NOSIGNAL) ==
         static_cast<ssize_t>(message.size());
}

}  // namespace robogame::hal
