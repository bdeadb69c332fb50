#include <fstream>
#include <sstream>

#include "app/config/config.hpp"

namespace robogame::config {

LoadResult load_config_text(std::string_view toml_text, std::string_view source_name) {
  LoadResult result;
  toml::table root;
  try {
    // Debian's toml++ is built with exceptions: a syntax error arrives as parse_error.
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& err) {
    result.errors.push_back(
        {"<syntax>", std::string(err.description()), static_cast<std::uint32_t>(err.source().begin.line)});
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
  load_control_section(reader, result.config.control);
  load_store_section(reader, result.config.store);
  load_game_core_sections(reader, result.config.controller);
  load_perception_section(reader, result.config.controller.perception);
  reader.finish();
  result.errors = reader.errors();
  return result;
}

LoadResult load_config_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    LoadResult result;
    result.errors.push_back({"<file>", "cannot read the configuration file", 0});
    return result;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return load_config_text(text.str(), path);
}

}  // namespace robogame::config
