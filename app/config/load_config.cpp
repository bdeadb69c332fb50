#include "app/config/config.hpp"

#include <filesystem>
#include <system_error>

namespace robogame::config {
namespace {

// The same file for both names: equal after resolving what exists of them (symbolic links, "..", "//").
bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec_a;
  std::error_code ec_b;
  const std::filesystem::path ca = std::filesystem::weakly_canonical(a, ec_a);
  const std::filesystem::path cb = std::filesystem::weakly_canonical(b, ec_b);
  if (ec_a || ec_b) {
    return std::filesystem::path(a).lexically_normal() == std::filesystem::path(b).lexically_normal();
  }
  return ca == cb;
}

// The control server binds its socket at [control] socket: that name must not be a file the service
// keeps (the database and its companions) or the configuration itself. The server also refuses to remove
// anything but a socket; this check says so before the start, naming both keys.
void check_socket_path(ConfigReader& reader, const Config& config, const std::string* config_path) {
  const std::string& socket = config.control.socket;
  if (socket.empty()) {
    return;
  }
  const std::string& db = config.store.database.path;
  struct Kept {
    std::string path;
    const char* what;
  };
  const Kept kept[] = {{db, "store.path, the database"},
                       {db + "-wal", "store.path's write-ahead log (-wal)"},
                       {db + "-shm", "store.path's shared-memory file (-shm)"},
                       {db + ".lock", "store.path's lock file (.lock)"}};
  for (const Kept& k : kept) {
    if (!db.empty() && same_file(socket, k.path)) {
      reader.section("control").error(
          "socket", "\"" + socket + "\" is also " + k.what + "; the socket needs a file of its own");
      return;
    }
  }
  if (config_path != nullptr && same_file(socket, *config_path)) {
    reader.section("control").error(
        "socket", "\"" + socket + "\" is the configuration file itself; the socket needs a file of its own");
  }
}

LoadResult load_config(std::string_view toml_text, std::string_view source_name,
                       const std::string* config_path) {
  LoadResult result;
  toml::table root;
  if (!parse_document(toml_text, source_name, root, result.errors)) {
    return result;
  }
  ConfigReader reader(root);
  load_loop_section(reader, result.config.loop);
  load_log_section(reader, result.config.log);
  load_robot_section(reader, result.config.robot);
  load_safety_section(reader, result.config.controller);
  load_can_section(reader, result.config.can);
  load_drives_section(reader, result.config.drives);
  result.config.drives.max_motor_rpm = result.config.robot.max_motor_rpm;
  load_cup_section(reader, result.config.cup);
  load_laser_section(reader, result.config.laser);
  load_head_section(reader, result.config.head);
  load_devices_section(reader, result.config.devices);
  // One reopen policy for every device: the laser's driver reopens its port on the same back-off.
  result.config.laser.backoff_initial = result.config.devices.reopen_initial;
  result.config.laser.backoff_max = result.config.devices.reopen_max;
  load_control_section(reader, result.config.control);
  load_store_section(reader, result.config.store);
  load_game_core_sections(reader, result.config.controller);
  load_perception_section(reader, result.config.controller.perception, &result.config.leg_model);
  // The controller's kinematics (wheel setpoints, limits) use the [robot] geometry.
  const RobotConfig& robot = result.config.robot;
  motion::OmniModel& model = result.config.controller.model;
  model.base_radius_m = robot.base_radius_m;
  model.wheel_radius_m = robot.wheel_radius_m;
  model.gear_ratio = robot.gear_ratio;
  model.encoder_ticks_per_rev = static_cast<double>(robot.encoder_counts_per_rev);
  model.max_motor_rpm = robot.max_motor_rpm;
  check_socket_path(reader, result.config, config_path);
  reader.finish();
  result.errors = reader.errors();
  return result;
}

}  // namespace

LoadResult load_config_text(std::string_view toml_text, std::string_view source_name) {
  return load_config(toml_text, source_name, nullptr);
}

LoadResult load_config_file(const std::string& path) {
  std::string text;
  LoadResult result;
  if (!read_document(path, "configuration file", text, result.errors)) {
    return result;
  }
  return load_config(text, path, &path);
}

}  // namespace robogame::config
