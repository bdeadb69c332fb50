#include <string>

#include "app/config/config.hpp"

namespace robogame::config {
void load_laser_section(ConfigReader& reader, hal::urg::UrgParams& out) {
  ConfigSection s = reader.section("laser");
  out.device = s.string("device", out.device);
  out.baud = static_cast<int>(s.integer("baud", out.baud, 1200, 1'000'000));
  out.cluster = static_cast<std::uint8_t>(s.integer("cluster", out.cluster, 1, 99));
  out.scan_interval = static_cast<std::uint8_t>(s.integer("scan_interval", out.scan_interval, 0, 9));
  out.reply_timeout = s.seconds("reply_timeout_s", out.reply_timeout, 0.05, 5.0);
  out.drain_quiet = s.seconds("drain_quiet_s", out.drain_quiet, 0.01, 1.0);
  out.drain_max = s.seconds("drain_max_s", out.drain_max, 0.1, 10.0);
  out.scan_timeout = s.seconds("scan_timeout_s", out.scan_timeout, 0.15, 5.0);
  // One judge per fact: the core alone decides that the laser is stale.
  if (s.has("stale_after_s")) {
    (void)s.number("stale_after_s", 0.0, -1e300, 1e300);  // read, so it is not reported as unknown as well
    s.error("stale_after_s", "removed: the core alone judges the laser stale, [safety] laser_timeout_s");
  }
  // The laser's reopen back-off is the one of every device ([devices] reopen_initial_s, reopen_max_s).
  struct Moved {
    const char* old_key;
    const char* new_key;
  };
  for (const Moved m :
       {Moved{"backoff_initial_s", "reopen_initial_s"}, Moved{"backoff_max_s", "reopen_max_s"}}) {
    if (s.has(m.old_key)) {
      (void)s.number(m.old_key, 0.0, -1e300, 1e300);  // read, so it is not reported as unknown as well
      s.error(m.old_key, std::string("moved: one reopen back-off for every device, [devices] ") + m.new_key);
    }
  }
  out.max_consecutive_errors =
      static_cast<int>(s.integer("max_consecutive_errors", out.max_consecutive_errors, 0, 1000));
  out.max_repeated_timestamps =
      static_cast<int>(s.integer("max_repeated_timestamps", out.max_repeated_timestamps, 1, 1000));
}

void load_devices_section(ConfigReader& reader, DevicesConfig& out) {
  ConfigSection s = reader.section("devices");
  out.reopen_initial = s.seconds("reopen_initial_s", out.reopen_initial, 0.01, 5.0);
  out.reopen_max = s.seconds("reopen_max_s", out.reopen_max, 0.01, 30.0);
  if (out.reopen_max < out.reopen_initial) {
    s.error("reopen_max_s", "must not be below reopen_initial_s");
  }
}

}  // namespace robogame::config
