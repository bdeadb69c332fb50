#pragma once
// The operator's control protocol on the service's local Unix socket: one request line per connection,
// one reply line. Requests:
//   status            -> {"ticks":N,"overruns":N,"stop_reasons":N,"player":N,"paused":B,"stopped":B,...}
//   player ID         -> ok        (ID: 0 to 4294967295; 0 = unknown player)
//   pause | resume    -> ok
//   stop              -> ok        (zero velocity until resume)
//   db-copy NAME      -> ok        (a consistent copy of the store's file is at NAME in the control
//                                   socket's directory; NAME is kCopyPrefix + [A-Za-z0-9-]; robogame-tool db
//                                   reads a live file this way)
// Anything else gets "error: <why>". Parsing is separate from the socket so it can be tested alone.

#include <functional>
#include <string>
#include <string_view>

#include "app/robogame/operator_state.hpp"

namespace robogame::app {

// Longest request accepted; a longer one is refused without being read further.
inline constexpr std::size_t kMaxControlRequest = 128;

// What a db-copy file name starts with.
inline constexpr std::string_view kCopyPrefix = "robogame-db-copy-";

// Writes the copy for `db-copy NAME` (NAME already checked) and returns the reply line: "ok" or
// "error: ...". Runs on the control socket's thread, never on the loop's.
using DatabaseCopier = std::function<std::string(std::string_view name)>;

// Applies one request line (without the newline) to `state`; db-copy goes to `copy_database` (refused when
// empty: no store). Returns the reply line (without newline): the status JSON, "ok", or "error: ..."
// naming what was wrong.
std::string handle_control_request(std::string_view request, OperatorState& state,
                                   const DatabaseCopier& copy_database = {});

}  // namespace robogame::app
