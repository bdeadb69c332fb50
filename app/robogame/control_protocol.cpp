#include "app/robogame/control_protocol.hpp"

#include "app/text/trim.hpp"

#include <charconv>
#include <cstdio>

namespace robogame::app {
namespace {

using text::trim;

std::string status_json(const StatusSnapshot& s) {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "{\"ticks\":%llu,\"overruns\":%llu,\"stop_reasons\":%u,\"player\":%u,\"paused\":%s,"
                "\"stopped\":%s,\"command\":{\"vx\":%.3f,\"vy\":%.3f,\"omega\":%.3f}}",
                static_cast<unsigned long long>(s.ticks), static_cast<unsigned long long>(s.overruns),
                s.stop_reasons, s.player_id, s.paused ? "true" : "false", s.stopped ? "true" : "false",
                s.command_vx, s.command_vy, s.command_omega);
  return buf;
}

// `s` for quoting in a reply: bytes outside printable ASCII as \xHH, so that the reply stays one clean line
// whatever the request held (a form feed or carriage return echoed as it is would break the client's line).
std::string printable(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7F) {
      out += c;
    } else {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02X", u);
      out += hex;
    }
  }
  return out;
}

}  // namespace

std::string handle_control_request(std::string_view request, OperatorState& state) {
  request = trim(request);
  const std::size_t space = request.find(' ');
  const std::string_view verb = request.substr(0, space);
  const std::string_view arg =
      space == std::string_view::npos ? std::string_view{} : trim(request.substr(space));
  const bool has_arg = !arg.empty();

  if (verb == "status" && !has_arg) {
    return status_json(state.read());
  }
  if (verb == "player") {
    std::uint32_t id = 0;
    const auto [end, ec] = std::from_chars(arg.data(), arg.data() + arg.size(), id);
    if (!has_arg || ec != std::errc{} || end != arg.data() + arg.size()) {
      return "error: player needs an id from 0 to 4294967295, got '" + printable(arg) + "'";
    }
    state.player_id.store(id);
    return "ok";
  }
  if ((verb == "pause" || verb == "resume" || verb == "stop") && !has_arg) {
    if (verb == "pause") {
      state.paused.store(true);
    } else if (verb == "stop") {
      state.stopped.store(true);
    } else {
      state.paused.store(false);
      state.stopped.store(false);
    }
    return "ok";
  }
  if (verb.empty()) {
    return "error: empty request; one of status, player ID, pause, resume, stop";
  }
  if (verb == "status" || verb == "pause" || verb == "resume" || verb == "stop") {
    return "error: " + printable(verb) + " takes no argument";
  }
  return "error: unknown request '" + printable(verb) + "'; one of status, player ID, pause, resume, stop";
}

}  // namespace robogame::app
