#pragma once
// The rig's configuration (robogame-rig --config FILE): where its devices appear, the world it simulates,
// the safety envelope it checks, and what it writes into the service's configuration. Every key is
// documented in config/rig.toml; unknown keys, wrong types and out-of-range values are errors.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "app/config/config_reader.hpp"
#include "firmware/motion/kinematics.hpp"

namespace robogame::rig {

// What the rig measures the robot against. Defaults are the controller's own limits (docs/game.md).
struct EnvelopeParams {
  double max_speed_mps = 0.6;           // the controller's max_linear_speed
  double speed_tolerance = 0.05;        // fraction above the limit still counted as within it
  double max_accel_mps2 = 1.0;          // the controller's linear acceleration limit (speeding up)
  double accel_tolerance = 0.5;         // fraction: the drives' lag and 20 ms differencing blur the measure
  double min_person_distance_m = 0.45;  // centre to centre; the robot must not move towards the person inside
  double distance_tolerance_m = 0.05;   // a violation needs d < min - tolerance ...
  double approach_speed_mps = 0.05;     // ... while the robot moves towards the person faster than this
};

// The robot the rig simulates; the service's configuration gets the same geometry and laser mount, so the
// service's kinematics and perception see the world as the rig builds it.
struct RigRobotParams {
  std::string model = "robotino3";  // base preset: the rig's kinematics and the service's [robot] model
  motion::OmniModel kinematics = motion::robotino3();  // from the preset (wheel speeds <-> body velocity)
  double radius_m = 0.23;  // the body's radius: the world's collisions, service's robot_radius_m
  // The laser's pose on the base (x forward, y left, heading counter-clockwise): where the world casts its
  // scans from, and the service's [perception] laser_x_m, laser_y_m, laser_heading_deg.
  double laser_x_m = 0.12;
  double laser_y_m = 0.0;
  double laser_heading_deg = 0.0;
};

struct RigParams {
  std::string dir;                 // [rig] dir: where the devices appear (required)
  double tick_s = 0.02;            // world step
  double laser_period_s = 0.1;     // the emulated URG-04LX scan period (600 rpm)
  std::uint64_t seed = 1;          // the world's noise and the player's choices
  std::string scene;               // scene file; empty = the built-in lab (config/scenes/lab.toml)
  std::string player = "skilled";  // player preset (docs/simulator.md)
  int session_games = 10;          // games over which improving/declining players change
  double status_interval_s = 1.0;  // seconds between status lines; 0 = none
  std::string latency_log;         // file for scan-sent and setpoint-arrival times (bench); empty = none
  std::string ready_file;          // written once every device is up; empty = DIR/ready

  // What goes into the service's configuration.
  std::string service_config;  // empty = DIR/robogame.toml
  double service_rate_hz = 50.0;
  double service_health_interval_s = 1.0;
  // The service's [loop] realtime: its loop thread (only that one) under SCHED_FIFO, so that the rig's
  // timing checks do not depend on the machine being idle (a refusal is the service's warning, no more).
  bool service_realtime = true;
  int service_realtime_priority = 10;
  std::string can_log;         // the service's [can] log; empty = none
  std::string store_path;      // the service's [store] path; empty = DIR/robogame.db
  std::string control_socket;  // the service's [control] socket; empty = DIR/control.sock

  RigRobotParams robot;
  EnvelopeParams envelope;

  // Resolved paths of the devices under dir.
  std::string can_socket() const { return dir + "/can0.sock"; }
  std::string cup_fifo() const { return dir + "/cup.fifo"; }
  std::string head_socket() const { return dir + "/head.sock"; }
  std::string laser_link() const { return dir + "/laser"; }
  std::string control_fifo() const { return dir + "/control.fifo"; }
};

struct RigConfigResult {
  RigParams params;
  std::vector<config::ConfigError> errors;  // empty when valid
  bool ok() const { return errors.empty(); }
};

// Parses and checks the rig's TOML text. Returns the parameters (defaults filled in, paths resolved) and
// every problem found (syntax, type, range, unknown key, missing dir). Never throws.
RigConfigResult parse_rig_config(std::string_view toml_text, std::string_view source_name);
// Reads and parses a file; an unreadable file is one error with key "<file>". Never throws.
RigConfigResult load_rig_config(const std::string& path);

// The service's configuration text for this rig: its devices are the rig's (can unix socket, cup FIFO,
// laser pty link), with the rig's rate, health interval, CAN log, store path and control socket, and the
// robot the rig simulates (base geometry, body radius, laser mount). Returns the text; never fails.
std::string service_config_text(const RigParams& params);

}  // namespace robogame::rig
