#include "app/config/config.hpp"

namespace robogame::config {

void load_loop_section(ConfigReader& reader, LoopConfig& out) {
  ConfigSection s = reader.section("loop");
  out.rate_hz = s.number("rate_hz", out.rate_hz, 1.0, 1000.0);
  out.health_interval_s = s.number("health_interval_s", out.health_interval_s, 0.5, 3600.0);
  out.realtime = s.boolean("realtime", out.realtime);
  out.realtime_priority = s.integer("realtime_priority", out.realtime_priority, 1, 99);
  out.realtime_required = s.boolean("realtime_required", out.realtime_required);
  if (out.realtime_required && !out.realtime) {
    s.error("realtime_required", "needs realtime = true (it makes a refused SCHED_FIFO fatal)");
  }
}

void load_log_section(ConfigReader& reader, LogConfig& out) {
  ConfigSection s = reader.section("log");
  out.level = s.choice("level", out.level, {"trace", "debug", "info", "warn", "error", "critical", "off"});
}

}  // namespace robogame::config
