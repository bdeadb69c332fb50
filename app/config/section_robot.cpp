#include "app/config/config.hpp"

namespace robogame::config {
namespace {

// Facts.md section 5 (OpenRobotino API values); encoder counts to be checked on the hardware.
RobotConfig preset(std::string_view model) {
  RobotConfig r;
  r.model = std::string(model);
  if (model == "robotino2") {
    r.base_radius_m = 0.13;
    r.wheel_radius_m = 0.037;
    r.gear_ratio = 16.0;
    r.encoder_counts_per_rev = 2048;
  }
  return r;
}

}  // namespace

void load_robot_section(ConfigReader& reader, RobotConfig& out) {
  ConfigSection s = reader.section("robot");
  out = preset(s.choice("model", out.model, {"robotino3", "robotino2"}));
  out.base_radius_m = s.number("base_radius_m", out.base_radius_m, 0.05, 1.0);
  out.wheel_radius_m = s.number("wheel_radius_m", out.wheel_radius_m, 0.01, 0.5);
  out.gear_ratio = s.number("gear_ratio", out.gear_ratio, 1.0, 500.0);
  out.encoder_counts_per_rev = s.integer("encoder_counts_per_rev", out.encoder_counts_per_rev, 1, 1'000'000);
  out.max_motor_rpm = s.number("max_motor_rpm", out.max_motor_rpm, 1.0, 20000.0);
}

void load_safety_section(ConfigReader& reader, controller::ControllerParams& out) {
  ConfigSection s = reader.section("safety");
  out.laser_timeout = s.seconds("laser_timeout_s", out.laser_timeout, 0.05, 2.0);
  out.drives_timeout = s.seconds("drives_timeout_s", out.drives_timeout, 0.01, 1.0);
  out.cup_timeout = s.seconds("cup_timeout_s", out.cup_timeout, 0.05, 10.0);
}

}  // namespace robogame::config
