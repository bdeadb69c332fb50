#include "app/robogame/control_protocol.hpp"

#include <charconv>
#include <cmath>

#include "app/json/json_text.hpp"
#include "app/text/trim.hpp"

namespace robogame::app {
namespace {

using text::trim;

// Velocities to the millimetre (or milliradian) per second: the status is for people and scripts.
double rounded(double v) {
  return std::round(v * 1000.0) / 1000.0;
}

std::string status_json(const StatusSnapshot& s) {
  json::Object status;
  status["ticks"] = s.ticks;
  status["overruns"] = s.overruns;
  status["stop_reasons"] = s.stop_reasons;
  status["player"] = s.player_id;
  status["paused"] = s.paused;
  status["stopped"] = s.stopped;
  status["command"] = {
      {"vx", rounded(s.command_vx)}, {"vy", rounded(s.command_vy)}, {"omega", rounded(s.command_omega)}};
  return json::json_text(status);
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

// Whether `name` is a copy's file name: the prefix, then letters, digits and '-' only (no '/', no "..").
bool is_copy_name(std::string_view name) {
  if (name.size() <= kCopyPrefix.size() || name.substr(0, kCopyPrefix.size()) != kCopyPrefix) {
    return false;
  }
  for (const char c : name) {
    const bool alnum = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (!alnum && c != '-') {
      return false;
    }
  }
  return true;
}

}  // namespace

std::string handle_control_request(std::string_view request, OperatorState& state,
                                   const DatabaseCopier& copy_database) {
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
  if (verb == "db-copy") {
    if (!is_copy_name(arg)) {
      return "error: db-copy needs a file name of " + std::string(kCopyPrefix) +
             " followed by letters, digits and '-', got '" + printable(arg) + "'";
    }
    if (!copy_database) {
      return "error: db-copy: this service has no store";
    }
    return copy_database(arg);
  }
  if (verb.empty()) {
    return "error: empty request; one of status, player ID, pause, resume, stop, db-copy NAME";
  }
  if (verb == "status" || verb == "pause" || verb == "resume" || verb == "stop") {
    return "error: " + printable(verb) + " takes no argument";
  }
  return "error: unknown request '" + printable(verb) +
         "'; one of status, player ID, pause, resume, stop, db-copy NAME";
}

}  // namespace robogame::app
