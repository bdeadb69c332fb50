#include "app/config/config.hpp"

namespace robogame::config {

void load_control_section(ConfigReader& reader, ControlConfig& out) {
  ConfigSection s = reader.section("control");
  out.socket = s.string("socket", out.socket);
  if (!out.socket.empty() && out.socket.front() != '/') {
    s.error("socket", "\"" + out.socket + "\" must be an absolute path, or \"\" for no control socket");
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
