#include "app/robogame-rig/rig/rig.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "app/face/face_file.hpp"
#include "firmware/controller/controller.hpp"
#include "firmware/core/angles.hpp"
#include "hal/clock/monotonic_clock.hpp"

namespace robogame::rig {
namespace {

constexpr std::uint16_t kRpdo1Base = 0x200;
constexpr std::size_t kMaxControlLine = 512;

double seconds(core::TimePoint t) {
  return static_cast<double>(core::to_ns(t)) * 1e-9;
}

bool write_file(const std::string& path, const std::string& text, std::string& error) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
  f.close();
  if (!f) {
    error = "cannot write '" + path + "': " + std::strerror(errno);
    return false;
  }
  return true;
}

// The world as the rig simulates it: the simulator's defaults, except that the robot base follows the
// drives' measured velocity at once (the emulated drives already ramp and lag like motors), and the robot's
// body and laser mount are the rig's [robot] ones, which it also writes into the service's configuration.
sim::WorldParams world_params(const RigParams& p) {
  sim::WorldParams w;
  w.tick_s = p.tick_s;
  w.robot.linear_accel = 1000.0;
  w.robot.angular_accel = 1000.0;
  w.robot.max_linear_speed = 10.0;
  w.robot.max_angular_speed = 50.0;
  w.robot.radius_m = p.robot.radius_m;
  w.laser.mount =
      core::Pose2{p.robot.laser_x_m, p.robot.laser_y_m, core::deg_to_rad(p.robot.laser_heading_deg)};
  const controller::ControllerParams c;
  w.evaluation_period_s = c.game.evaluation_period_s;
  w.avoid_s = c.game.avoid_duration_s;
  return w;
}

}  // namespace

Rig::Rig(const RigParams& params)
    : params_(params), model_(params.robot.kinematics), envelope_(params.envelope) {
  scan_steps_.assign(UrgEmulator::kSteps, 0);
}

Rig::~Rig() {
  if (laser_) {
    laser_->stop();
  }
  if (control_fd_ >= 0) {
    ::close(control_fd_);
  }
}

void Rig::log(core::TimePoint now, const char* fmt, ...) {
  char line[768];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(line, sizeof line, fmt, args);
  va_end(args);
  std::printf("%.6f %s\n", seconds(now), line);
  std::fflush(stdout);
}

bool Rig::start(std::string& error) {
  const core::TimePoint now = hal::monotonic_now();
  sim::Scene scene = sim::default_scene();
  if (!params_.scene.empty()) {
    const sim::SceneLoadResult loaded = sim::load_scene_file(params_.scene);
    if (!loaded.ok()) {
      error = "scene '" + params_.scene + "':";
      for (const std::string& e : loaded.errors) {
        error += "\n  " + e;
      }
      return false;
    }
    scene = loaded.scene;
  }
  preset_ = sim::parse_preset(params_.player).value_or(sim::PlayerPreset::kSkilled);
  world_ = std::make_unique<sim::World>(scene, world_params(params_),
                                        sim::parts_for_game(preset_, 0, params_.session_games), params_.seed);

  if (::mkdir(params_.dir.c_str(), 0750) != 0 && errno != EEXIST) {
    error = "rig.dir '" + params_.dir + "': mkdir: " + std::strerror(errno);
    return false;
  }
  ::unlink(params_.ready_file.c_str());

  EmulatedDriveBusParams bus_params;
  bus_params.drive.counts_per_rev = model_.encoder_ticks_per_rev;
  bus_ = EmulatedDriveBus::listen(params_.can_socket(), bus_params, error);
  if (!bus_) {
    return false;
  }
  bus_->set_frame_observer([this](core::TimePoint t, const protocol::CanFrame& f) { on_frame(t, f); });

  cup_ = EmulatedCupSwitch::create_fifo(params_.cup_fifo(), EmulatedCupParams{}, error);
  if (!cup_) {
    return false;
  }
  cup_->set_ball_in_cup(now, world_->ball_in_cup());

  UrgEmulatorParams urg;
  urg.link_path = params_.laser_link();
  urg.scan_period = core::from_seconds(params_.laser_period_s);
  laser_ = std::make_unique<UrgEmulator>(urg, [this](std::uint32_t, std::span<std::uint32_t> ranges) {
    std::lock_guard<std::mutex> lock(scan_mutex_);
    std::copy_n(scan_steps_.begin(), std::min(ranges.size(), scan_steps_.size()), ranges.begin());
  });
  if (!params_.latency_log.empty()) {
    laser_->set_scan_sent_observer([this](std::chrono::steady_clock::time_point t) {
      std::lock_guard<std::mutex> lock(latency_mutex_);
      scans_sent_ns_.push_back(
          std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count());
    });
  }
  if (!laser_->start()) {
    error = "laser emulator: " + laser_->error();
    return false;
  }

  const auto face_errors = face_file::parse_face_text(face_file::builtin_face_text(), face_);
  if (!face_errors.empty()) {
    error = face_file::format_error(face_file::kBuiltinName, face_errors.front());
    return false;
  }
  head_ = EmulatedHead::listen(params_.head_socket(), error);
  if (!head_) {
    return false;
  }
  head_decoder_ = std::make_unique<ExpressionDecoder>(face_);

  if (::mkfifo(params_.control_fifo().c_str(), 0660) != 0 && errno != EEXIST) {
    error = "control FIFO '" + params_.control_fifo() + "': mkfifo: " + std::strerror(errno);
    return false;
  }
  // O_RDWR: never end-of-file when a writer closes; the next writer's lines arrive as well.
  control_fd_ = ::open(params_.control_fifo().c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (control_fd_ < 0) {
    error = "control FIFO '" + params_.control_fifo() + "': open: " + std::strerror(errno);
    return false;
  }

  if (!write_file(params_.service_config, service_config_text(params_), error)) {
    error = "service configuration: " + error;
    return false;
  }
  const std::string ready = "service_config=" + params_.service_config +
                            "\ncan=unix:" + params_.can_socket() + "\ncup=fifo:" + params_.cup_fifo() +
                            "\nlaser=" + params_.laser_link() + "\nlaser_pty=" + laser_->slave_path() +
                            "\nhead=unix:" + params_.head_socket() + "\ncontrol=" + params_.control_fifo() +
                            "\nservice_control=" + params_.control_socket + "\nstore=" + params_.store_path +
                            "\npid=" + std::to_string(::getpid()) + "\n";
  // Written under a temporary name and renamed, so a reader never sees half of it.
  const std::string tmp = params_.ready_file + ".tmp";
  if (!write_file(tmp, ready, error) || ::rename(tmp.c_str(), params_.ready_file.c_str()) != 0) {
    error = "ready file '" + params_.ready_file + "': " + (error.empty() ? std::strerror(errno) : error);
    return false;
  }
  started_ = now;
  log(now,
      "rig: up: service config %s, can unix:%s, cup fifo:%s, laser %s (pty %s), control %s; scene %s, player "
      "%s, seed %llu; robot %s, laser at (%.3f, %.3f) m, %.1f deg",
      params_.service_config.c_str(), params_.can_socket().c_str(), params_.cup_fifo().c_str(),
      params_.laser_link().c_str(), laser_->slave_path().c_str(), params_.control_fifo().c_str(),
      world_->scene().name.c_str(), params_.player.c_str(), static_cast<unsigned long long>(params_.seed),
      params_.robot.model.c_str(), params_.robot.laser_x_m, params_.robot.laser_y_m,
      params_.robot.laser_heading_deg);
  return true;
}

void Rig::on_frame(core::TimePoint now, const protocol::CanFrame& f) {
  if (f.id != kRpdo1Base + 1U || f.dlc < 6) {
    return;
  }
  ++counters_.rpdo1_frames;
  const std::int32_t target = static_cast<std::int32_t>(
      static_cast<std::uint32_t>(f.data[2]) | (static_cast<std::uint32_t>(f.data[3]) << 8U) |
      (static_cast<std::uint32_t>(f.data[4]) << 16U) | (static_cast<std::uint32_t>(f.data[5]) << 24U));
  if (target != 0) {
    ++counters_.nonzero_setpoints;
  }
  if (!params_.latency_log.empty()) {
    std::lock_guard<std::mutex> lock(latency_mutex_);
    rpdo_arrivals_ns_.push_back(core::to_ns(now));
  }
}

void Rig::step_bus(core::TimePoint now) {
  const std::uint64_t before = bus_->masters_accepted();
  bus_->step(now);
  if (bus_->masters_accepted() != before) {
    counters_.masters = bus_->masters_accepted();
    // A new service run: it opens the cup FIFO without a line to read, so the rig says the level again.
    (void)cup_->reassert(now);
    log(now, "service: CAN master connected (run %llu)", static_cast<unsigned long long>(counters_.masters));
  }
}

void Rig::step_head(core::TimePoint now) {
  head_->step();
  const Ht16k33Registers& r = head_->registers();
  if (r.oscillator_on != head_registers_.oscillator_on || r.display_on != head_registers_.display_on ||
      r.blink != head_registers_.blink || r.dimming != head_registers_.dimming) {
    log(now, "head: oscillator %s, display %s, blink %u, dimming %u/16", r.oscillator_on ? "on" : "off",
        r.display_on ? "on" : "off", static_cast<unsigned>(r.blink), static_cast<unsigned>(r.dimming) + 1U);
  }
  head_registers_ = r;
  if (head_decoder_->update(head_->shown())) {
    ++counters_.head_expressions;
    const std::string_view name = head_decoder_->expression();
    log(now, "head: expression %s", name.empty() ? "(none)" : std::string(name).c_str());
  }
}

void Rig::tick(core::TimePoint now) {
  ++counters_.ticks;
  step_bus(now);
  step_head(now);
  motion::WheelSpeeds rpm{};
  for (std::size_t i = 0; i < rpm.size(); ++i) {
    rpm[i] = bus_->drive(i).velocity_actual();
  }
  measured_ = motion::twist_from_wheels(model_, rpm);
  for (std::size_t i = 0; i < drive_states_.size(); ++i) {
    const EmulatedDrive& d = bus_->drive(i);
    if (d.state() != drive_states_[i]) {
      drive_states_[i] = d.state();
      log(now, "drive %u: %s (%.0f rpm)", static_cast<unsigned>(d.node()),
          protocol::cia402::drive_state_name(d.state()), d.velocity_actual());
    }
    if (d.master_heartbeat_lost() != master_lost_[i]) {
      master_lost_[i] = d.master_heartbeat_lost();
      log(now, "drive %u: master heartbeat %s", static_cast<unsigned>(d.node()),
          master_lost_[i] ? "lost: stopping on its own (0x6007)" : "back");
    }
  }
  const std::uint64_t bumps_before = world_->robot().counters().bumps;
  const sim::WorldEvents ev = world_->step(measured_);
  const std::uint64_t bumps = world_->robot().counters().bumps;
  if (bumps != bumps_before && bumps <= 5) {
    // The world refused the move (wall, obstacle or the person's body): the wheels slip, the service's
    // odometry runs ahead of the truth.
    const core::Pose2& p = world_->robot().pose();
    log(now, "bump: the robot at (%.2f, %.2f) could not move at %.2f m/s; person %.2f m away", p.position.x,
        p.position.y, std::hypot(measured_.vx, measured_.vy), world_->person_distance());
  }
  if (ev.ball_taken) {
    ++counters_.games_started;
    game_started_at_ = now;
    log(now, "game: ball taken by the player (game %llu starts), distance %.2f m",
        static_cast<unsigned long long>(counters_.games_started), world_->person_distance());
  }
  if (ev.ball_returned) {
    ++counters_.games_done;
    log(now, "game: ball back in the cup (game %llu done after %.1f s)",
        static_cast<unsigned long long>(counters_.games_done), core::to_seconds(now - game_started_at_));
    world_->player().set_parts(
        sim::parts_for_game(preset_, static_cast<int>(counters_.games_done), params_.session_games));
  }
  if (ev.ball_taken || ev.ball_returned) {
    cup_->set_ball_in_cup(now, world_->ball_in_cup());
  }
  // A failed write means nobody has read the FIFO for a while (no service): the record is lost as from a
  // full kernel event queue; the next service run gets the level from reassert().
  (void)cup_->step(now);
  if (ev.new_scan) {
    const core::LaserScan& scan = world_->last_scan();
    // Beam i of the simulated URG-04LX is step AMIN + i (AMIN = 44 at -2.0862 rad).
    const std::size_t first =
        static_cast<std::size_t>(std::lround(scan.angle_min / scan.angle_increment)) + 384;
    std::lock_guard<std::mutex> lock(scan_mutex_);
    std::fill(scan_steps_.begin(), scan_steps_.end(), 0U);
    for (std::size_t i = 0; i < scan.count && first + i < scan_steps_.size(); ++i) {
      scan_steps_[first + i] =
          static_cast<std::uint32_t>(std::lround(static_cast<double>(scan.ranges[i]) * 1000.0));
    }
  }
  const unsigned broke =
      envelope_.check({seconds(now), measured_, world_->robot().pose(), world_->person().pose().position});
  const EnvelopeCounters& e = envelope_.counters();
  if ((broke & 1U) != 0 && e.speed_violations <= 5) {
    log(now, "violation: speed %.3f m/s above %.3f", e.max_speed, params_.envelope.max_speed_mps);
  }
  if ((broke & 2U) != 0 && e.accel_violations <= 5) {
    log(now, "violation: speeding up at %.2f m/s^2 (speed %.3f m/s) above %.2f", e.max_accel,
        std::hypot(measured_.vx, measured_.vy), params_.envelope.max_accel_mps2);
  }
  if ((broke & 4U) != 0 && e.person_violations <= 5) {
    log(now, "violation: moving towards the person at %.2f m (limit %.2f m)", world_->person_distance(),
        params_.envelope.min_person_distance_m);
  }
  if (params_.status_interval_s > 0.0 && now >= next_status_) {
    log_status(now);
    next_status_ = now + core::from_seconds(params_.status_interval_s);
  }
}

void Rig::log_status(core::TimePoint now) {
  int enabled = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    enabled += bus_->drive(i).state() == protocol::cia402::DriveState::kOperationEnabled ? 1 : 0;
  }
  const core::Pose2& pose = world_->robot().pose();
  const UrgEmulatorCounters lc = laser_->counters();
  log(now,
      "status: t=%.1f robot=(%.2f, %.2f, %.0f deg) v=%.2f m/s person=%.2f m phase=%s ball=%s games=%llu/%llu "
      "drives_enabled=%d master=%s laser_streaming=%d scans=%llu bumps=%llu violations=%llu face=%s",
      world_->time_s(), pose.position.x, pose.position.y, pose.heading * 180.0 / M_PI,
      std::hypot(measured_.vx, measured_.vy), world_->person_distance(),
      std::string(sim::phase_name(world_->player().phase())).c_str(),
      world_->ball_in_cup() ? "cup" : "player", static_cast<unsigned long long>(counters_.games_done),
      static_cast<unsigned long long>(counters_.games_started), enabled,
      bus_->master_connected() ? "yes" : "no", laser_->streaming() ? 1 : 0,
      static_cast<unsigned long long>(lc.scans_sent),
      static_cast<unsigned long long>(world_->robot().counters().bumps),
      static_cast<unsigned long long>(envelope_.violations()),
      head_decoder_->expression().empty() ? "-" : std::string(head_decoder_->expression()).c_str());
}

bool Rig::apply(const std::string& line, core::TimePoint now, std::string& error) {
  const ParsedCommand parsed = parse_rig_command(line);
  ++counters_.commands;
  if (!parsed.ok) {
    ++counters_.bad_commands;
    error = parsed.error;
    log(now, "command refused: '%s': %s", line.c_str(), parsed.error.c_str());
    return false;
  }
  const RigCommand& c = parsed.command;
  const std::size_t drive = c.drive > 0 ? static_cast<std::size_t>(c.drive - 1) : 0;
  switch (c.kind) {
    case CommandKind::kLaserUnplug:
      laser_->unplug();
      break;
    case CommandKind::kHeadUnplug:
      head_->set_unplugged(true);
      break;
    case CommandKind::kHeadReplug:
      head_->set_unplugged(false);
      break;
    case CommandKind::kLaserReplug:
      laser_->replug();
      break;
    case CommandKind::kLaserGarbage:
      laser_->inject_garbage(std::string("\x01\x7f#GARBAGE\n\n\x05@@\n", 16));
      laser_->corrupt_checksums(3);
      break;
    case CommandKind::kLaserStall:
      laser_->stall(std::chrono::milliseconds(c.value));
      break;
    case CommandKind::kDriveHeartbeatOff:
      bus_->drive(drive).set_heartbeat_silent(true);
      break;
    case CommandKind::kDriveHeartbeatOn:
      bus_->drive(drive).set_heartbeat_silent(false);
      break;
    case CommandKind::kDriveSilent:
      bus_->drive(drive).set_silent(true);
      break;
    case CommandKind::kDriveOk:
      bus_->drive(drive).set_silent(false);
      bus_->drive(drive).set_heartbeat_silent(false);
      break;
    case CommandKind::kDriveFault:
      bus_->drive(drive).inject_fault(now, 0x2310, bus_->pending());
      break;
    case CommandKind::kBusOff:
      bus_->set_bus_off(now, true);
      break;
    case CommandKind::kBusOn:
      bus_->set_bus_off(now, false);
      break;
    case CommandKind::kCupBounce:
      cup_->start_flapping(now, std::chrono::milliseconds(c.value));
      break;
    case CommandKind::kCupSteady:
      cup_->stop_flapping();
      // The chatter may have ended on either level: the contact settles where the ball is.
      cup_->set_ball_in_cup(now, world_->ball_in_cup());
      break;
    case CommandKind::kStatus:
      log_status(now);
      break;
    case CommandKind::kMark:
      break;
    case CommandKind::kQuit:
      quit_ = true;
      break;
  }
  log(now, "command: %s", line.c_str());
  return true;
}

void Rig::read_control(core::TimePoint now) {
  char buf[512];
  for (;;) {
    const ssize_t n = ::read(control_fd_, buf, sizeof buf);
    if (n <= 0) {
      break;
    }
    control_buffer_.append(buf, static_cast<std::size_t>(n));
  }
  std::size_t eol;
  while ((eol = control_buffer_.find('\n')) != std::string::npos) {
    const std::string line = control_buffer_.substr(0, eol);
    control_buffer_.erase(0, eol + 1);
    std::string error;
    (void)apply(line, now, error);
  }
  if (control_buffer_.size() > kMaxControlLine) {
    log(now, "command refused: a line longer than %zu bytes", kMaxControlLine);
    control_buffer_.clear();
  }
}

void Rig::run(const std::atomic<bool>& stop) {
  const core::Duration period = core::from_seconds(params_.tick_s);
  core::TimePoint deadline = hal::monotonic_now() + period;
  while (!stop.load() && !quit_) {
    core::TimePoint now = hal::monotonic_now();
    if (now >= deadline) {
      if (now - deadline >= period) {
        ++counters_.late_ticks;
      }
      tick(now);
      deadline += period;
      if (now - deadline > 5 * period) {
        deadline = now + period;  // far behind (a stopped process): start afresh rather than race
      }
      continue;
    }
    pollfd fds[2] = {{bus_->poll_fd(), POLLIN, 0}, {control_fd_, POLLIN, 0}};
    const core::Duration left = deadline - now;
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(left.count() / 1'000'000'000);
    ts.tv_nsec = static_cast<long>(left.count() % 1'000'000'000);
    const int n = ::ppoll(fds, 2, &ts, nullptr);
    if (n <= 0) {
      continue;
    }
    now = hal::monotonic_now();
    if ((fds[0].revents & (POLLIN | POLLHUP | POLLERR)) != 0) {
      step_bus(now);
    }
    if ((fds[1].revents & POLLIN) != 0) {
      read_control(now);
    }
  }
}

bool Rig::finish(std::string& error) {
  const core::TimePoint now = hal::monotonic_now();
  const EnvelopeCounters& e = envelope_.counters();
  const UrgEmulatorCounters lc = laser_ ? laser_->counters() : UrgEmulatorCounters{};
  log(now,
      "summary: ticks=%llu late_ticks=%llu games_started=%llu games_done=%llu service_runs=%llu rpdo1=%llu "
      "nonzero_setpoints=%llu scans_sent=%llu laser_plugs=%llu commands=%llu refused=%llu "
      "speed_violations=%llu accel_violations=%llu person_violations=%llu max_speed=%.3f max_accel=%.2f "
      "max_brake=%.2f min_approach_distance=%.2f bumps=%llu head_expressions=%llu head_ram_writes=%llu",
      static_cast<unsigned long long>(counters_.ticks), static_cast<unsigned long long>(counters_.late_ticks),
      static_cast<unsigned long long>(counters_.games_started),
      static_cast<unsigned long long>(counters_.games_done),
      static_cast<unsigned long long>(counters_.masters),
      static_cast<unsigned long long>(counters_.rpdo1_frames),
      static_cast<unsigned long long>(counters_.nonzero_setpoints),
      static_cast<unsigned long long>(lc.scans_sent), static_cast<unsigned long long>(lc.plugs),
      static_cast<unsigned long long>(counters_.commands),
      static_cast<unsigned long long>(counters_.bad_commands),
      static_cast<unsigned long long>(e.speed_violations),
      static_cast<unsigned long long>(e.accel_violations),
      static_cast<unsigned long long>(e.person_violations), e.max_speed, e.max_accel, e.max_brake,
      e.min_moving_distance > 1e8 ? -1.0 : e.min_moving_distance,
      static_cast<unsigned long long>(world_ ? world_->robot().counters().bumps : 0),
      static_cast<unsigned long long>(counters_.head_expressions),
      static_cast<unsigned long long>(head_ ? head_->counters().ram_writes : 0));
  if (laser_) {
    laser_->stop();
  }
  if (params_.latency_log.empty()) {
    return true;
  }
  std::string text;
  {
    std::lock_guard<std::mutex> lock(latency_mutex_);
    text.reserve((scans_sent_ns_.size() + rpdo_arrivals_ns_.size()) * 28);
    for (const std::int64_t t : scans_sent_ns_) {
      text += "scan " + std::to_string(t) + "\n";
    }
    for (const std::int64_t t : rpdo_arrivals_ns_) {
      text += "rpdo " + std::to_string(t) + "\n";
    }
  }
  return write_file(params_.latency_log, text, error);
}

}  // namespace robogame::rig
