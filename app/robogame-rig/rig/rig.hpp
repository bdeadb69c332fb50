#pragma once
// robogame-rig's core: the simulator's world (app/robogame-sim/sim: the same room, person, player models
// and ball hand-over as robogame-sim) run in real time behind the emulated devices the service talks to:
//
//   DIR/can0.sock     three CiA 402 drives (unix SEQPACKET CAN); their measured motor speeds move the
//                     simulated robot (forward kinematics of the Robotino 3 base)
//   DIR/laser         symlink to the URG-04LX emulator's pty; its scans are the world's ray-cast scans
//   DIR/cup.fifo      the cup switch's edge events; the world's hand-over opens and closes it
//   DIR/head.sock     the head's HT16K33 (unix SEQPACKET, one datagram per I2C write); its RAM is decoded
//                     back to the face's expressions (logged as `head: expression NAME`)
//   DIR/control.fifo  fault injection and requests (rig_command.hpp)
//
// One thread runs the world and the drives, waiting in ppoll() for the CAN socket, the control FIFO and the
// next world tick, so frames from the service are answered (and time-stamped) when they arrive; the URG
// emulator has its own thread and reads the latest world scan under a mutex. The rig logs what it sees
// (hand-overs, games, faults, a status line), checks the safety envelope itself and counts violations.

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "app/robogame-rig/emulators/cup/emulated_cup.hpp"
#include "app/robogame-rig/emulators/drives/emulated_drive_bus.hpp"
#include "app/robogame-rig/emulators/head/emulated_head.hpp"
#include "app/robogame-rig/emulators/urg/urg_emulator.hpp"
#include "app/robogame-rig/rig/envelope_monitor.hpp"
#include "app/robogame-rig/rig/rig_command.hpp"
#include "app/robogame-rig/rig/rig_config.hpp"
#include "app/robogame-sim/sim/world.hpp"
#include "firmware/motion/kinematics.hpp"

namespace robogame::rig {

struct RigCounters {
  std::uint64_t ticks = 0;
  std::uint64_t late_ticks = 0;     // world ticks that started more than one tick after their deadline
  std::uint64_t games_started = 0;  // the ball taken from the cup
  std::uint64_t games_done = 0;     // the ball back in the cup
  std::uint64_t commands = 0;
  std::uint64_t bad_commands = 0;
  std::uint64_t masters = 0;       // CAN masters (service runs) seen
  std::uint64_t rpdo1_frames = 0;  // setpoint frames from the master
  std::uint64_t nonzero_setpoints = 0;
  std::uint64_t head_expressions = 0;  // expression changes decoded from the head's chip
};

class Rig {
 public:
  explicit Rig(const RigParams& params);
  ~Rig();
  Rig(const Rig&) = delete;
  Rig& operator=(const Rig&) = delete;

  // Loads the scene, creates the directory and every device, writes the service's configuration and then
  // the ready file (device paths, one `key=value` a line). Returns false with `error` naming the file or
  // device that failed.
  bool start(std::string& error);
  // Runs until `stop` is set or a `quit` command. Returns nothing; device errors are logged, not fatal.
  void run(const std::atomic<bool>& stop);
  // Logs the summary line and writes the latency log (when configured). Returns false with `error` when
  // the latency log could not be written.
  bool finish(std::string& error);

  // Applies one command at `now` (also used by tests). Returns false with `error` for a refused line.
  bool apply(const std::string& line, core::TimePoint now, std::string& error);

  const RigCounters& counters() const { return counters_; }
  const EnvelopeMonitor& envelope() const { return envelope_; }
  const sim::World& world() const { return *world_; }

 private:
  void tick(core::TimePoint now);
  void step_bus(core::TimePoint now);
  void read_control(core::TimePoint now);
  void log_status(core::TimePoint now);
  void step_head(core::TimePoint now);
  void log(core::TimePoint now, const char* fmt, ...) __attribute__((format(printf, 3, 4)));
  void on_frame(core::TimePoint now, const protocol::CanFrame& f);

  RigParams params_;
  motion::OmniModel model_;
  std::unique_ptr<sim::World> world_;
  sim::PlayerPreset preset_ = sim::PlayerPreset::kSkilled;
  std::unique_ptr<EmulatedDriveBus> bus_;
  std::unique_ptr<EmulatedCupSwitch> cup_;
  std::unique_ptr<UrgEmulator> laser_;
  std::unique_ptr<EmulatedHead> head_;
  face::FaceTable face_;  // the built-in face file, as the service's [head] frames = ""
  std::unique_ptr<ExpressionDecoder> head_decoder_;
  Ht16k33Registers head_registers_;  // as last logged
  int control_fd_ = -1;
  std::string control_buffer_;
  bool quit_ = false;

  // The latest world scan as URG steps (mm), read by the emulator's thread.
  std::mutex scan_mutex_;
  std::vector<std::uint32_t> scan_steps_;

  EnvelopeMonitor envelope_;
  RigCounters counters_;
  core::TimePoint started_{};
  core::TimePoint next_status_{};
  core::TimePoint game_started_at_{};
  core::Twist2 measured_;
  std::array<protocol::cia402::DriveState, 3> drive_states_{};
  std::array<bool, 3> master_lost_{};

  // Latency measurement: when each streamed scan's last byte left the emulator, and when each RPDO1 of the
  // first drive arrived (host monotonic ns).
  std::mutex latency_mutex_;
  std::vector<std::int64_t> scans_sent_ns_;
  std::vector<std::int64_t> rpdo_arrivals_ns_;
};

}  // namespace robogame::rig
