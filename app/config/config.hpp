#pragma once
// The service's whole configuration, typed. Each section has its own loader (section_*.cpp) that reads its
// table with ConfigReader and documents its keys in config/robogame.toml.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "app/config/config_reader.hpp"
#include "firmware/controller/controller.hpp"
#include "hal/can/can_transport.hpp"
#include "hal/drive/drive_bus.hpp"
#include "hal/gpio/cup_switch.hpp"
#include "hal/head/head_display.hpp"
#include "hal/store/store.hpp"
#include "hal/urg/urg_driver.hpp"

namespace robogame::config {

struct LoopConfig {
  double rate_hz = 50.0;                // control loop rate
  double health_interval_s = 10.0;      // seconds between health lines in the log
  bool realtime = false;                // SCHED_FIFO and mlockall for the service (a warning when refused)
  std::int64_t realtime_priority = 50;  // SCHED_FIFO priority when realtime
  bool realtime_required = false;       // realtime refused: the service exits instead of running without
};

struct LogConfig {
  std::string level = "info";  // trace, debug, info, warn, error, critical, off
};

// Geometry of the omni base (facts.md section 5). Presets fill it; single keys may override a preset.
struct RobotConfig {
  std::string model = "robotino3";
  double base_radius_m = 0.175;  // centre to wheel
  double wheel_radius_m = 0.060;
  double gear_ratio = 32.0;                    // motor revolutions per wheel revolution
  std::int64_t encoder_counts_per_rev = 2000;  // per motor revolution
  double max_motor_rpm = 3000.0;               // ours: the drives' rated speed, a hard ceiling for setpoints
};

// How every device is reopened when it cannot be opened or went away (drives, cup switch, laser): after a
// wait that doubles from reopen_initial up to reopen_max, back to reopen_initial once it works again.
struct DevicesConfig {
  core::Duration reopen_initial = core::from_seconds(0.1);
  core::Duration reopen_max = core::from_seconds(1.0);
};

// The operator's local control socket (robogame-tool ctl).
struct ControlConfig {
  std::string socket = "/run/robogame/control.sock";  // empty = no control socket
  std::string group;                                  // group allowed to connect; empty = service's group
  std::int64_t mode = 0660;                           // permission bits of the socket file
};

struct Config {
  LoopConfig loop;
  LogConfig log;
  RobotConfig robot;
  controller::ControllerParams controller;
  // [perception] leg_model; controller.perception.leg_model is set from it by whoever loads the model
  // (app/leg_model resolve_leg_model), since the configuration holds no model itself.
  std::string leg_model = "builtin";
  hal::can::CanParams can;
  hal::drive::DriveParams drives;  // max_motor_rpm comes from [robot]
  hal::gpio::CupSwitchParams cup;
  hal::urg::UrgParams laser;   // its backoff_initial/backoff_max are [devices] reopen_initial/reopen_max
  hal::head::HeadParams head;  // [head]; the face file it names is loaded by the program (app/face)
  DevicesConfig devices;
  ControlConfig control;
  store::StoreParams store;  // [store]; on_game_durable is set by the code that owns the store, not the file
};

struct LoadResult {
  Config config;
  std::vector<ConfigError> errors;  // empty when the file is valid
  bool ok() const { return errors.empty(); }
};

// Parses TOML text and checks every value. Returns the configuration (defaults where a value was bad) and
// every error found: syntax errors, wrong types, out-of-range values and unknown keys. Never throws.
LoadResult load_config_text(std::string_view toml_text, std::string_view source_name);

// Reads and checks a file. An unreadable file is reported as one error with key "<file>".
LoadResult load_config_file(const std::string& path);

// Section loaders, one per table. Each reads only its own table.
void load_loop_section(ConfigReader& reader, LoopConfig& out);
void load_log_section(ConfigReader& reader, LogConfig& out);
void load_robot_section(ConfigReader& reader, RobotConfig& out);
void load_safety_section(ConfigReader& reader, controller::ControllerParams& out);
void load_can_section(ConfigReader& reader, hal::can::CanParams& out);
void load_drives_section(ConfigReader& reader, hal::drive::DriveParams& out);
void load_cup_section(ConfigReader& reader, hal::gpio::CupSwitchParams& out);
void load_laser_section(ConfigReader& reader, hal::urg::UrgParams& out);
void load_head_section(ConfigReader& reader, hal::head::HeadParams& out);
void load_devices_section(ConfigReader& reader, DevicesConfig& out);
void load_control_section(ConfigReader& reader, ControlConfig& out);
void load_store_section(ConfigReader& reader, store::StoreParams& out);
// The game core's tables: [game], [cbr], [motion], [envelope], [roam], [field] (section_game.cpp), then the
// checks across them (the approach point outside the minimum person distance).
void load_game_section(ConfigReader& reader, game::GameParams& out);
void load_cbr_section(ConfigReader& reader, cbr::CbrParams& out);
void load_motion_section(ConfigReader& reader, motion::MotionLimits& out);
void load_envelope_section(ConfigReader& reader, motion::EnvelopeParams& out);
void load_roam_section(ConfigReader& reader, motion::RoamParams& out);
void load_field_section(ConfigReader& reader, field::FieldParams& out);
void load_game_core_sections(ConfigReader& reader, controller::ControllerParams& out);
// [perception] with its sub-tables, into the controller's perception parameters.
// `leg_model`, when given, receives [perception] leg_model: "builtin" (the model built in from
// config/leg_model.txt), "none" (the hand-written leg tests) or the path of a model file.
void load_perception_section(ConfigReader& reader, perception::Params& out, std::string* leg_model = nullptr);

// Applies "name=value" assignments named as in the [perception] section ("tracker.gate_base=0.4",
// "static_map.enabled=false") to `params`, each parsed and range-checked as in the file (for the tools'
// --set). Returns every error (key "perception.NAME", or "<override>" for a malformed assignment, which
// applies none); a value with an error leaves its field unchanged.
std::vector<ConfigError> apply_perception_overrides(std::span<const std::string> assignments,
                                                    perception::Params& params);

}  // namespace robogame::config
