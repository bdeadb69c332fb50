#include "app/robogame-rig/rig/rig_config.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

namespace robogame::rig {
namespace {

void load_envelope(config::ConfigSection s, EnvelopeParams& e) {
  e.max_speed_mps = s.number("max_speed_mps", e.max_speed_mps, 0.01, 5.0);
  e.speed_tolerance = s.number("speed_tolerance", e.speed_tolerance, 0.0, 1.0);
  e.max_accel_mps2 = s.number("max_accel_mps2", e.max_accel_mps2, 0.01, 20.0);
  e.accel_tolerance = s.number("accel_tolerance", e.accel_tolerance, 0.0, 5.0);
  e.min_person_distance_m = s.number("min_person_distance_m", e.min_person_distance_m, 0.0, 5.0);
  e.distance_tolerance_m = s.number("distance_tolerance_m", e.distance_tolerance_m, 0.0, 1.0);
  e.approach_speed_mps = s.number("approach_speed_mps", e.approach_speed_mps, 0.0, 1.0);
}

void load_robot(config::ConfigSection s, RigRobotParams& r) {
  r.model = s.choice("model", r.model, {"robotino3", "robotino2"});
  r.kinematics = r.model == "robotino2" ? motion::robotino2() : motion::robotino3();
  r.radius_m = s.number("radius_m", r.radius_m, 0.1, 1.0);
  r.laser_x_m = s.number("laser_x_m", r.laser_x_m, -1.0, 1.0);
  r.laser_y_m = s.number("laser_y_m", r.laser_y_m, -1.0, 1.0);
  r.laser_heading_deg = s.number("laser_heading_deg", r.laser_heading_deg, -180.0, 180.0);
}

// The shortest text that reads back as the same double: the service gets exactly the rig's geometry.
std::string exact(double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc{} ? std::string(buf, end) : std::string("nan");
}

// TOML basic strings: backslash and quote escaped (paths from the rig's own file).
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
    }
    out += c;
  }
  return out + "\"";
}

}  // namespace

RigConfigResult parse_rig_config(std::string_view toml_text, std::string_view source_name) {
  RigConfigResult result;
  toml::table root;
  if (!config::parse_document(toml_text, source_name, root, result.errors)) {
    return result;
  }
  config::ConfigReader reader(root);
  RigParams& p = result.params;
  {
    config::ConfigSection s = reader.section("rig");
    p.dir = s.string("dir", p.dir);
    if (p.dir.empty()) {
      s.error("dir", "required: the directory the rig's devices appear in (e.g. \"/run/robogame-rig\")");
    } else if (p.dir.front() != '/') {
      s.error("dir", "must be an absolute path (the service is started from another directory)");
    } else if (p.dir.size() > 80) {
      s.error("dir", "too long: the CAN socket path DIR/can0.sock must fit a unix socket address");
    }
    p.tick_s = s.number("tick_s", p.tick_s, 0.001, 0.1);
    p.laser_period_s = s.number("laser_period_s", p.laser_period_s, 0.05, 0.2);
    p.seed = static_cast<std::uint64_t>(s.integer("seed", static_cast<std::int64_t>(p.seed), 0, INT64_MAX));
    p.scene = s.string("scene", p.scene);
    p.player = s.choice("player", p.player,
                        {"unskilled", "skilled", "improving", "declining", "sideways", "schedule"});
    p.session_games = static_cast<int>(s.integer("session_games", p.session_games, 1, 100000));
    p.status_interval_s = s.number("status_interval_s", p.status_interval_s, 0.0, 3600.0);
    p.latency_log = s.string("latency_log", p.latency_log);
    p.ready_file = s.string("ready_file", p.ready_file);
  }
  {
    config::ConfigSection s = reader.section("service");
    p.service_config = s.string("config", p.service_config);
    p.service_rate_hz = s.number("rate_hz", p.service_rate_hz, 1.0, 1000.0);
    p.service_health_interval_s = s.number("health_interval_s", p.service_health_interval_s, 0.5, 3600.0);
    p.service_realtime = s.boolean("realtime", p.service_realtime);
    p.service_realtime_priority =
        static_cast<int>(s.integer("realtime_priority", p.service_realtime_priority, 1, 99));
    p.can_log = s.string("can_log", p.can_log);
    p.store_path = s.string("store_path", p.store_path);
    p.control_socket = s.string("control_socket", p.control_socket);
  }
  load_robot(reader.section("robot"), p.robot);
  load_envelope(reader.section("envelope"), p.envelope);
  reader.finish();
  result.errors = reader.errors();
  if (!p.dir.empty()) {
    if (p.ready_file.empty()) {
      p.ready_file = p.dir + "/ready";
    }
    if (p.service_config.empty()) {
      p.service_config = p.dir + "/robogame.toml";
    }
    if (p.store_path.empty()) {
      p.store_path = p.dir + "/robogame.db";
    }
    if (p.control_socket.empty()) {
      p.control_socket = p.dir + "/control.sock";
    }
  }
  return result;
}

RigConfigResult load_rig_config(const std::string& path) {
  std::string text;
  RigConfigResult result;
  if (!config::read_document(path, "rig configuration file", text, result.errors)) {
    return result;
  }
  return parse_rig_config(text, path);
}

std::string service_config_text(const RigParams& p) {
  std::ostringstream o;
  const motion::OmniModel& k = p.robot.kinematics;
  o << "# Written by robogame-rig: the service's devices are the rig's emulated ones under " << p.dir << ".\n"
    << "[loop]\nrate_hz = " << p.service_rate_hz << "\nhealth_interval_s = " << p.service_health_interval_s
    << "\nrealtime = " << (p.service_realtime ? "true" : "false")
    << "\nrealtime_priority = " << p.service_realtime_priority
    << "\n\n# The robot the rig simulates.\n[robot]\nmodel = " << quoted(p.robot.model)
    << "\nbase_radius_m = " << exact(k.base_radius_m) << "\nwheel_radius_m = " << exact(k.wheel_radius_m)
    << "\ngear_ratio = " << exact(k.gear_ratio)
    << "\nencoder_counts_per_rev = " << std::lround(k.encoder_ticks_per_rev)
    << "\n\n[envelope]\nrobot_radius_m = " << exact(p.robot.radius_m)
    << "\n\n[perception]\nlaser_x_m = " << exact(p.robot.laser_x_m)
    << "\nlaser_y_m = " << exact(p.robot.laser_y_m)
    << "\nlaser_heading_deg = " << exact(p.robot.laser_heading_deg) << "\n\n"
    << "[can]\ninterface = " << quoted("unix:" + p.can_socket()) << "\nlog = " << quoted(p.can_log) << "\n\n"
    << "[cup]\nsource = " << quoted("fifo:" + p.cup_fifo()) << "\nrig_initial_active = true\n\n"
    << "[laser]\ndevice = " << quoted(p.laser_link()) << "\n\n"
    << "[head]\ndevice = " << quoted("unix:" + p.head_socket()) << "\n\n"
    << "[control]\nsocket = " << quoted(p.control_socket) << "\n\n"
    << "[store]\npath = " << quoted(p.store_path) << "\n";
  return o.str();
}

}  // namespace robogame::rig
