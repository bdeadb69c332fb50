#pragma once
// One decoded SCIP 2.0 reply as a JSON object (robogame-tool scip-decode prints one per line).

#include "app/json/json_text.hpp"
#include "firmware/protocol/scip/decoder.hpp"

namespace robogame::json {

// Fields: echo, command, status and status_class (when there is a status), timestamp, info and
// info_warnings (VV/PP/II), first_step, last_step, cluster, remaining and ranges (scans), error and
// error_line (rejected or truncated replies). The strings are the raw bytes of the capture, so they go
// through json_text()'s policy (controls escaped, invalid UTF-8 replaced).
Object scip_reply_json(const protocol::scip::Reply& reply);

}  // namespace robogame::json
