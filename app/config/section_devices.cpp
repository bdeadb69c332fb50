// The [can], [drives] and [cup] sections: the parameters of hal/can, hal/drive and hal/gpio. Defaults are
// the modules' own (docs/can.md, docs/gpio.md); every key is documented in config/robogame.toml.
#include "app/config/config.hpp"

namespace robogame::config {
void load_can_section(ConfigReader& reader, hal::can::CanParams& out) {
  ConfigSection s = reader.section("can");
  out.interface = s.string("interface", out.interface);
  if (out.interface.empty() || out.interface == "unix:") {
    s.error("interface", "must name a SocketCAN interface (\"can0\") or the rig's socket (\"unix:/path\")");
  }
  out.log_path = s.string("log", out.log_path);
  out.max_frames_per_read = static_cast<std::size_t>(
      s.integer("max_frames_per_read", static_cast<std::int64_t>(out.max_frames_per_read), 1, 1024));
}

void load_drives_section(ConfigReader& reader, hal::drive::DriveParams& out) {
  ConfigSection s = reader.section("drives");
  for (std::size_t i = 0; i < hal::drive::kDrives; ++i) {
    const std::string key = "node_id_" + std::to_string(i + 1);
    out.node_ids[i] = static_cast<std::uint8_t>(s.integer(key, out.node_ids[i], 1, 127));
  }
  out.master_node_id = static_cast<std::uint8_t>(s.integer("master_node_id", out.master_node_id, 1, 127));
  for (std::size_t i = 0; i < hal::drive::kDrives; ++i) {
    for (std::size_t j = i + 1; j < hal::drive::kDrives; ++j) {
      if (out.node_ids[i] == out.node_ids[j]) {
        s.error("node_id_" + std::to_string(j + 1), "the same node id as node_id_" + std::to_string(i + 1));
      }
    }
    if (out.node_ids[i] == out.master_node_id) {
      s.error("master_node_id", "the same node id as node_id_" + std::to_string(i + 1));
    }
  }
  out.boot_timeout = s.seconds("boot_timeout_s", out.boot_timeout, 0.1, 60.0);
  out.sdo_timeout = s.seconds("sdo_timeout_s", out.sdo_timeout, 0.005, 5.0);
  out.sdo_attempts = static_cast<unsigned>(s.integer("sdo_attempts", out.sdo_attempts, 1, 10));
  out.enable_timeout = s.seconds("enable_timeout_s", out.enable_timeout, 0.05, 30.0);
  out.retry_delay = s.seconds("retry_delay_s", out.retry_delay, 0.0, 60.0);
  out.recovery_hold = s.seconds("recovery_hold_s", out.recovery_hold, 0.0, 60.0);
  out.drive_heartbeat_ms =
      static_cast<std::uint16_t>(s.integer("drive_heartbeat_ms", out.drive_heartbeat_ms, 1, 1000));
  out.heartbeat_timeout = s.seconds("heartbeat_timeout_s", out.heartbeat_timeout, 0.005, 5.0);
  if (s.has("tpdo_timeout_s")) {
    (void)s.number("tpdo_timeout_s", 0.0, -1e300, 1e300);  // read, so it is not reported as unknown as well
    s.error("tpdo_timeout_s",
            "removed: the core alone judges the drives' TPDO1s stale, [safety] drives_timeout_s");
  }
  out.master_heartbeat_ms =
      static_cast<std::uint16_t>(s.integer("master_heartbeat_ms", out.master_heartbeat_ms, 1, 1000));
  out.drive_consumer_ms =
      static_cast<std::uint16_t>(s.integer("drive_consumer_ms", out.drive_consumer_ms, 1, 10000));
  if (out.heartbeat_timeout <= std::chrono::milliseconds(out.drive_heartbeat_ms)) {
    s.error("heartbeat_timeout_s", "must be longer than drive_heartbeat_ms, or every heartbeat is late");
  }
  if (out.drive_consumer_ms <= out.master_heartbeat_ms) {
    s.error("drive_consumer_ms", "must be longer than master_heartbeat_ms, or the drives stop between beats");
  }
  out.profile_acceleration =
      static_cast<std::uint32_t>(s.integer("profile_acceleration", out.profile_acceleration, 1, 10'000'000));
  out.profile_deceleration =
      static_cast<std::uint32_t>(s.integer("profile_deceleration", out.profile_deceleration, 1, 10'000'000));
  out.quick_stop_deceleration = static_cast<std::uint32_t>(
      s.integer("quick_stop_deceleration", out.quick_stop_deceleration, 1, 10'000'000));
  out.quick_stop_option =
      static_cast<std::int16_t>(s.integer("quick_stop_option", out.quick_stop_option, 0, 8));
  out.abort_connection_option =
      static_cast<std::int16_t>(s.integer("abort_connection_option", out.abort_connection_option, 1, 3));
  const std::string mapping =
      s.choice("mapping", out.mapping == hal::drive::MappingMode::kCheck ? "check" : "configure",
               {"configure", "check"});
  out.mapping = mapping == "check" ? hal::drive::MappingMode::kCheck : hal::drive::MappingMode::kConfigure;
  out.map_position = s.boolean("map_position", out.map_position);
  out.units_per_rpm = s.number("units_per_rpm", out.units_per_rpm, 1e-3, 1e6);
}

void load_cup_section(ConfigReader& reader, hal::gpio::CupSwitchParams& out) {
  ConfigSection s = reader.section("cup");
  out.source = s.string("source", out.source);
  if (out.source != "gpio" && (out.source.rfind("fifo:", 0) != 0 || out.source.size() <= 5)) {
    s.error("source", "must be \"gpio\" or \"fifo:/path\"");
  }
  out.chip = s.string("chip", out.chip);
  out.line = s.string("line", out.line);
  if (out.line.empty()) {
    s.error("line", "must name the line or give its offset");
  }
  out.active_low = s.boolean("active_low", out.active_low);
  static constexpr std::string_view kBiasNames[] = {"as-is", "disable", "pull-up", "pull-down"};
  const std::string bias = s.choice("bias", kBiasNames[static_cast<std::size_t>(out.bias)],
                                    {"as-is", "disable", "pull-up", "pull-down"});
  for (std::size_t i = 0; i < 4; ++i) {
    if (bias == kBiasNames[i]) {
      out.bias = static_cast<hal::gpio::Bias>(i);
    }
  }
  out.rig_initial_active = s.boolean("rig_initial_active", out.rig_initial_active);
  if (s.has("debounce_ms")) {
    (void)s.number("debounce_ms", 0.0, -1e300, 1e300);  // read, so it is not reported as unknown as well
    s.error(
        "debounce_ms",
        "removed: the core alone settles the cup's level, [game] cup_settle_s (the flap check's burst gap is "
        "[cup] burst_gap_ms)");
  }
  out.monitor.burst_gap = std::chrono::milliseconds(s.integer(
      "burst_gap_ms", std::chrono::duration_cast<std::chrono::milliseconds>(out.monitor.burst_gap).count(), 1,
      1000));
  out.monitor.flap_window = s.seconds("flap_window_s", out.monitor.flap_window, 0.1, 60.0);
  out.monitor.flap_bursts = static_cast<unsigned>(s.integer("flap_bursts", out.monitor.flap_bursts, 2, 64));
  out.monitor.flap_edges = static_cast<unsigned>(s.integer("flap_edges", out.monitor.flap_edges, 2, 64));
  out.monitor.stuck_active_after = s.seconds("stuck_active_s", out.monitor.stuck_active_after, 0.0, 86400.0);
  out.max_events_per_poll =
      static_cast<unsigned>(s.integer("max_events_per_poll", out.max_events_per_poll, 1, 4096));
}

}  // namespace robogame::config
