#include "app/config/config.hpp"

#include <sys/un.h>

namespace robogame::config {
namespace {

// sockaddr_un::sun_path holds 108 bytes on Linux, the last one the terminating NUL.
constexpr std::size_t kMaxSocketPathBytes = sizeof(sockaddr_un{}.sun_path) - 1;
static_assert(kMaxSocketPathBytes == 107, "the message below names 107");

}  // namespace

void load_control_section(ConfigReader& reader, ControlConfig& out) {
  ConfigSection s = reader.section("control");
  out.socket = s.string("socket", out.socket);
  if (!out.socket.empty() && out.socket.front() != '/') {
    s.error("socket", "\"" + out.socket + "\" must be an absolute path, or \"\" for no control socket");
    out.socket = ControlConfig{}.socket;
  } else if (out.socket.size() > kMaxSocketPathBytes) {
    s.error("socket", "\"" + out.socket + "\" is " + std::to_string(out.socket.size()) +
                          " bytes long; a unix socket path has at most 107");
    out.socket = ControlConfig{}.socket;
  }
  out.group = s.string("group", out.group);
  // Only owner and group bits make sense: the socket is never for everybody.
  out.mode = s.integer("mode", out.mode, 0600, 0660);
  if ((out.mode & 0117) != 0) {
    s.error("mode", "only the bits of 0660 may be set (read/write for owner and group)");
    out.mode = ControlConfig{}.mode;
  }
}

}  // namespace robogame::config
