#include "app/robogame-rig/rig/rig_command.hpp"

#include <charconv>
#include <vector>

namespace robogame::rig {
namespace {

std::vector<std::string_view> words(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) {
      ++i;
    }
    std::size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t' && s[j] != '\r') {
      ++j;
    }
    if (j > i) {
      out.push_back(s.substr(i, j - i));
    }
    i = j;
  }
  return out;
}

bool to_int(std::string_view s, std::int64_t min, std::int64_t max, std::int64_t& out) {
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || end != s.data() + s.size() || v < min || v > max) {
    return false;
  }
  out = v;
  return true;
}

ParsedCommand ok(CommandKind kind) {
  ParsedCommand p;
  p.ok = true;
  p.command.kind = kind;
  return p;
}

ParsedCommand refused(std::string why) {
  ParsedCommand p;
  p.error = std::move(why);
  return p;
}

ParsedCommand parse_laser(const std::vector<std::string_view>& w) {
  if (w.size() == 2 && w[1] == "unplug") {
    return ok(CommandKind::kLaserUnplug);
  }
  if (w.size() == 2 && w[1] == "replug") {
    return ok(CommandKind::kLaserReplug);
  }
  if (w.size() == 2 && w[1] == "garbage") {
    return ok(CommandKind::kLaserGarbage);
  }
  if (w.size() == 3 && w[1] == "stall") {
    ParsedCommand p = ok(CommandKind::kLaserStall);
    if (!to_int(w[2], 1, 600000, p.command.value)) {
      return refused("laser stall needs milliseconds from 1 to 600000, got '" + std::string(w[2]) + "'");
    }
    return p;
  }
  return refused("laser: one of 'laser unplug', 'laser replug', 'laser garbage', 'laser stall MS'");
}

ParsedCommand parse_drive(const std::vector<std::string_view>& w) {
  std::int64_t node = 0;
  if (w.size() != 3 || !to_int(w[1], 1, 3, node)) {
    return refused("drive: 'drive N heartbeat-off|heartbeat-on|silent|ok|fault' with N from 1 to 3");
  }
  ParsedCommand p;
  if (w[2] == "heartbeat-off") {
    p = ok(CommandKind::kDriveHeartbeatOff);
  } else if (w[2] == "heartbeat-on") {
    p = ok(CommandKind::kDriveHeartbeatOn);
  } else if (w[2] == "silent") {
    p = ok(CommandKind::kDriveSilent);
  } else if (w[2] == "ok") {
    p = ok(CommandKind::kDriveOk);
  } else if (w[2] == "fault") {
    p = ok(CommandKind::kDriveFault);
  } else {
    return refused("drive " + std::to_string(node) + ": unknown action '" + std::string(w[2]) +
                   "'; one of heartbeat-off, heartbeat-on, silent, ok, fault");
  }
  p.command.drive = static_cast<int>(node);
  return p;
}

ParsedCommand parse_cup(const std::vector<std::string_view>& w) {
  if (w.size() >= 2 && w[1] == "bounce" && w.size() <= 3) {
    ParsedCommand p = ok(CommandKind::kCupBounce);
    p.command.value = 30;
    if (w.size() == 3 && !to_int(w[2], 1, 10000, p.command.value)) {
      return refused("cup bounce takes a period in milliseconds from 1 to 10000, got '" + std::string(w[2]) +
                     "'");
    }
    return p;
  }
  if (w.size() == 2 && w[1] == "steady") {
    return ok(CommandKind::kCupSteady);
  }
  return refused("cup: one of 'cup bounce [PERIOD_MS]', 'cup steady'");
}

}  // namespace

ParsedCommand parse_rig_command(std::string_view line) {
  const std::vector<std::string_view> w = words(line);
  if (w.empty()) {
    return refused("empty command; see 'robogame-rig --help' for the list");
  }
  const std::string_view verb = w[0];
  if (verb == "laser") {
    return parse_laser(w);
  }
  if (verb == "drive") {
    return parse_drive(w);
  }
  if (verb == "cup") {
    return parse_cup(w);
  }
  if (verb == "head") {
    if (w.size() == 2 && (w[1] == "unplug" || w[1] == "replug")) {
      return ok(w[1] == "unplug" ? CommandKind::kHeadUnplug : CommandKind::kHeadReplug);
    }
    return refused("head: one of 'head unplug', 'head replug'");
  }
  if (verb == "bus-off" || verb == "bus-on" || verb == "status" || verb == "quit") {
    if (w.size() != 1) {
      return refused(std::string(verb) + " takes no argument");
    }
    return ok(verb == "bus-off"  ? CommandKind::kBusOff
              : verb == "bus-on" ? CommandKind::kBusOn
              : verb == "status" ? CommandKind::kStatus
                                 : CommandKind::kQuit);
  }
  if (verb == "mark") {
    ParsedCommand p = ok(CommandKind::kMark);
    const std::size_t at = line.find("mark") + 4;
    std::string_view rest = line.substr(at);
    while (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t')) {
      rest.remove_prefix(1);
    }
    while (!rest.empty() && (rest.back() == ' ' || rest.back() == '\r' || rest.back() == '\t')) {
      rest.remove_suffix(1);
    }
    p.command.text = std::string(rest);
    return p;
  }
  return refused("unknown command '" + std::string(verb) + "'; see 'robogame-rig --help' for the list");
}

const char* rig_command_usage() {
  return "fault and control commands, one per line into DIR/control.fifo:\n"
         "  laser unplug | laser replug      the URG-04LX's pty disappears / a fresh sensor appears\n"
         "  laser garbage                    junk between replies and 3 scans with a wrong checksum\n"
         "  laser stall MS                   the sensor is silent for MS milliseconds\n"
         "  drive N heartbeat-off|heartbeat-on   drive N (1..3) stops / resumes its heartbeat\n"
         "  drive N silent | drive N ok      drive N sends nothing at all / again\n"
         "  drive N fault                    drive N faults (EMCY 0x2310)\n"
         "  bus-off | bus-on                 the CAN controller goes off the bus / restarts\n"
         "  cup bounce [PERIOD_MS]           the switch contact chatters (default every 30 ms)\n"
         "  cup steady                       the chatter ends; the level follows the ball again\n"
         "  head unplug | head replug        the head's LED driver is gone / back (from reset)\n"
         "  status                           one status line now\n"
         "  mark TEXT                        TEXT into the rig's log\n"
         "  quit                             stop the rig\n";
}

}  // namespace robogame::rig
