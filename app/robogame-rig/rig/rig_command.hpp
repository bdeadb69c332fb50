#pragma once
// Fault injection and other requests to a running rig, one text line each (written into DIR/control.fifo):
//
//   laser unplug | laser replug        the URG-04LX's pty disappears / a fresh sensor appears
//   laser garbage                      junk bytes between replies and 3 scans with a wrong checksum
//   laser stall MS                     the sensor is silent for MS milliseconds
//   drive N heartbeat-off | heartbeat-on   drive N (1..3) stops / resumes sending its heartbeat
//   drive N silent | ok                drive N sends nothing at all / again
//   drive N fault                      drive N faults (EMCY 0x2310, fault reaction, fault)
//   bus-off | bus-on                   the CAN controller goes off the bus / restarts
//   cup bounce [PERIOD_MS]             the switch contact chatters every PERIOD_MS (default 30) ...
//   cup steady                         ... until this; the level then follows the ball again
//   head unplug | head replug          the head's HT16K33 is gone (socket removed) / back from reset
//   status                             one status line now
//   mark TEXT                          TEXT into the rig's log (tests mark their phases)
//   quit                               the rig stops (as on SIGTERM)

#include <cstdint>
#include <string>
#include <string_view>

namespace robogame::rig {

enum class CommandKind : std::uint8_t {
  kLaserUnplug,
  kLaserReplug,
  kLaserGarbage,
  kLaserStall,
  kDriveHeartbeatOff,
  kDriveHeartbeatOn,
  kDriveSilent,
  kDriveOk,
  kDriveFault,
  kBusOff,
  kBusOn,
  kCupBounce,
  kCupSteady,
  kHeadUnplug,
  kHeadReplug,
  kStatus,
  kMark,
  kQuit,
};

struct RigCommand {
  CommandKind kind = CommandKind::kStatus;
  int drive = 0;           // 1..3 for drive commands
  std::int64_t value = 0;  // milliseconds for laser stall and cup bounce
  std::string text;        // mark
};

struct ParsedCommand {
  bool ok = false;
  RigCommand command;
  std::string error;  // why the line was refused, naming what is allowed
};

// Parses one line (surrounding blanks ignored). Returns the command, or ok = false with the reason; never
// throws.
ParsedCommand parse_rig_command(std::string_view line);

// The usage text listing every command. Never fails.
const char* rig_command_usage();

}  // namespace robogame::rig
