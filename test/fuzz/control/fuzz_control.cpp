// Fuzzes the operator's control protocol (handle_control_request): the input is split at newlines into
// requests applied in turn to one OperatorState, as a series of connections would. Checked per request:
//  - the reply is one line of printable ASCII: not empty, no newline, control byte or raw byte echoed;
//  - a refused request (an error reply) leaves the state as it was: nothing malformed is executed;
//  - a request with a control byte in it (other than the blanks space, tab and CR) is always refused;
//  - a player ID that changed is a number written in the request;
//  - a status request changes nothing.
// The checks read only the reply's first word and the state, so they hold for any reply format that says
// "error" for a refusal.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "app/robogame/control_protocol.hpp"
#include "test/fuzz/fuzz_check.hpp"

namespace app = robogame::app;

namespace {

struct Requested {
  std::uint32_t player;
  bool paused;
  bool stopped;
  friend bool operator==(const Requested&, const Requested&) = default;
};

Requested snapshot(const app::OperatorState& s) {
  return {s.player_id.load(), s.paused.load(), s.stopped.load()};
}

bool is_refusal(std::string_view reply) {
  return reply.starts_with("error") || reply.find("\"error\"") != std::string_view::npos;
}

bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

// A control byte (or DEL) that is not one of the protocol's blanks (space, tab, CR: a CRLF client's line).
bool has_inner_control_byte(std::string_view r) {
  while (!r.empty() && is_blank(r.front())) {
    r.remove_prefix(1);
  }
  while (!r.empty() && is_blank(r.back())) {
    r.remove_suffix(1);
  }
  for (char c : r) {
    const auto u = static_cast<unsigned char>(c);
    if ((u < 0x20 && !is_blank(c)) || u == 0x7F) {
      return true;
    }
  }
  return false;
}

bool mentions_number(std::string_view request, std::uint32_t id) {
  const std::string digits = std::to_string(id);
  for (std::size_t at = request.find(digits); at != std::string_view::npos;
       at = request.find(digits, at + 1)) {
    // The whole number, possibly with leading zeros: no further digit right after it.
    const std::size_t end = at + digits.size();
    if (end == request.size() || request[end] < '0' || request[end] > '9') {
      return true;
    }
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  app::OperatorState state;
  app::StatusSnapshot published;
  published.ticks = size;
  published.player_id = 7;
  state.publish(published);
  while (true) {
    const std::size_t nl = rest.find('\n');
    const std::string_view request = rest.substr(0, nl);
    const Requested before = snapshot(state);
    const std::string reply = app::handle_control_request(request, state);
    const Requested after = snapshot(state);

    FUZZ_CHECK(!reply.empty());
    for (char c : reply) {
      FUZZ_CHECK(static_cast<unsigned char>(c) >= 0x20 &&
                 static_cast<unsigned char>(c) < 0x7F);  // printable ASCII
    }
    if (is_refusal(reply)) {
      FUZZ_CHECK(after == before);
    }
    if (has_inner_control_byte(request)) {
      FUZZ_CHECK(is_refusal(reply));
    }
    if (after.player != before.player) {
      FUZZ_CHECK(mentions_number(request, after.player));
    }
    if (reply.starts_with("{") && !is_refusal(reply)) {
      FUZZ_CHECK(after == before);  // the status reply reports, it never changes anything
    }
    if (nl == std::string_view::npos) {
      break;
    }
    rest.remove_prefix(nl + 1);
  }
  return 0;
}
