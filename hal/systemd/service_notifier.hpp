#pragma once
// The systemd notification protocol (sd_notify(3)), spoken directly over the datagram socket named by
// NOTIFY_SOCKET. The socket is opened once at start-up, so that the loop's watchdog pings are one
// non-blocking send each: no allocation, no lookup of the environment per tick.

#include <string>
#include <string_view>

#include "firmware/core/time.hpp"

namespace robogame::hal {

class ServiceNotifier {
 public:
  ServiceNotifier() = default;
  ServiceNotifier(const ServiceNotifier&) = delete;
  ServiceNotifier& operator=(const ServiceNotifier&) = delete;
  ~ServiceNotifier();

  // Reads NOTIFY_SOCKET and WATCHDOG_USEC (honouring WATCHDOG_PID) from the environment and connects.
  // Returns false with `error` set when NOTIFY_SOCKET is set but unusable. Without NOTIFY_SOCKET (not run
  // by systemd) it returns true and every send is a no-op.
  bool open_from_environment(std::string& error);
  // Same, with the values given instead of read (for tests). An empty socket path disables notification.
  bool open(std::string_view socket_path, core::Duration watchdog_interval, std::string& error);

  bool enabled() const { return fd_ >= 0; }
  // Half of WATCHDOG_USEC (systemd's advice), or zero when the watchdog is off.
  core::Duration watchdog_ping_interval() const { return ping_interval_; }

  // Each returns false when the message could not be sent (socket gone, buffer full); never blocks.
  bool notify_ready() { return send("READY=1"); }
  bool notify_stopping() { return send("STOPPING=1"); }
  bool ping_watchdog() { return send("WATCHDOG=1"); }
  // Sends `message` verbatim, e.g. "STATUS=roaming".
  bool send(std::string_view message);

 private:
  int fd_ = -1;
  core::Duration ping_interval_{};
};

}  // namespace robogame::hal
