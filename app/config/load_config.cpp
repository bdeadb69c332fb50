#include "app/config/config.hpp"

namespace robogame::config {

LoadResult load_config_text(std::string_view toml_text, std::string_view source_name) {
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
  reader.finish();
  result.errors = reader.errors();
  return result;
}

LoadResult load_config_file(const std::string& path) {
  std::string text;
  LoadResult result;
  if (!read_document(path, "configuration file", text, result.errors)) {
    return result;
  }
  return load_config_text(text, path);
}

}  // namespace robogame::config
