#pragma once
// The operator's control protocol on the service's local Unix socket: one request line per connection,
// one reply line. Requests:
//   status            -> {"ticks":N,"overruns":N,"stop_reasons":N,"player":N,"paused":B,"stopped":B,...}
//   player ID         -> ok        (ID: 0 to 4294967295; 0 = unknown player)
//   pause | resume    -> ok
//   stop              -> ok        (zero velocity until resume)
// Anything else gets "error: <why>". Parsing is separate from the socket so it can be tested alone.

#include <string>
#include <string_view>

#include "app/robogame/operator_state.hpp"

namespace robogame::app {

// Longest request accepted; a longer one is refused without being read further.
inline constexpr std::size_t kMaxControlRequest = 128;

// Applies one request line (without the newline) to `state`. Returns the reply line (without newline):
// the status JSON, "ok", or "error: ..." naming what was wrong.
std::string handle_control_request(std::string_view request, OperatorState& state);

}  // namespace robogame::app
