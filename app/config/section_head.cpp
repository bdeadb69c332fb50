// The [head] section: the head's LED matrix (hal/head, docs/head.md). Every key is documented in
// config/robogame.toml.
#include "app/config/config.hpp"

namespace robogame::config {

void load_head_section(ConfigReader& reader, hal::head::HeadParams& out) {
  ConfigSection s = reader.section("head");
  out.enabled = s.boolean("enabled", out.enabled);
  out.device = s.string("device", out.device);
  if (out.device.empty() || out.device == "unix:") {
    s.error("device", "must name an i2c-dev device (\"/dev/i2c-1\") or the rig's socket (\"unix:/path\")");
  }
  out.address = static_cast<std::uint8_t>(s.integer("address", out.address, 0x70, 0x77));
  out.brightness = static_cast<std::uint8_t>(s.integer("brightness", out.brightness, 0, 15));
  out.frames = s.string("frames", out.frames);
}

}  // namespace robogame::config
