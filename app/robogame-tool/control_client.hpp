#pragma once
// One request to the running service over its local control socket (app/robogame/control_protocol.hpp),
// for `ctl` and for `db` reading a live database through a copy.

#include <chrono>
#include <string>

namespace robogame::tool {

inline constexpr const char* kDefaultControlSocket = "/run/robogame/control.sock";
inline constexpr std::chrono::milliseconds kControlReplyTimeout{3000};

// Sends `request` (one line, without newline) to the socket at `socket_path` and reads the reply line,
// all within kControlReplyTimeout. When the deadline passes, the connection is shut down, which withdraws
// the request (the service runs no request whose client has gone), and a reply that had already arrived
// still counts. Returns true with `reply` (without newline, possibly "error: ..."), or false with `error`
// saying why there is none (socket path too long, unreachable, send failed, no reply in time).
bool control_request(const std::string& socket_path, std::string request, std::string& reply,
                     std::string& error);

}  // namespace robogame::tool
