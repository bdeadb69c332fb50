// Fuzzes the configuration loader from text (load_config_text). Checked on every input:
//  - every error names a key and says what is wrong, on a line of the text (or 0 when unknown);
//  - whatever the text, every value the service relies on for safety is within its documented range
//    (config/robogame.toml): a bad value falls back to its default, never through to the robot;
//  - values derived from others agree (the drives' and the kinematics' rpm ceiling is [robot]'s), and an
//    accepted configuration keeps the cross-key rules (distinct CAN node ids, back-off order);
//  - the document printed back as TOML loads to the same verdict and the same values (round trip).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <string_view>

#include "app/config/config.hpp"
#include "test/fuzz/fuzz_check.hpp"

namespace cfg = robogame::config;

namespace {

bool within(double v, double lo, double hi) {
  return std::isfinite(v) && v >= lo && v <= hi;
}

bool seconds_within(robogame::core::Duration d, double lo_s, double hi_s) {
  const double s = std::chrono::duration<double>(d).count();
  return s >= lo_s - 1e-9 && s <= hi_s + 1e-9;
}

// The ranges are the ones the section loaders document (config/robogame.toml).
void check_limits(const cfg::Config& c) {
  FUZZ_CHECK(within(c.loop.rate_hz, 1.0, 1000.0));
  FUZZ_CHECK(within(c.loop.health_interval_s, 0.5, 3600.0));
  FUZZ_CHECK(c.loop.realtime_priority >= 1 && c.loop.realtime_priority <= 99);
  const auto& lim = c.controller.limits;
  FUZZ_CHECK(within(lim.max_linear_speed, 0.05, 2.0));
  FUZZ_CHECK(within(lim.max_angular_speed, 0.1, 6.0));
  FUZZ_CHECK(within(lim.max_linear_accel, 0.1, 10.0));
  FUZZ_CHECK(within(lim.max_angular_accel, 0.1, 30.0));
  FUZZ_CHECK(seconds_within(c.controller.laser_timeout, 0.05, 2.0));
  FUZZ_CHECK(seconds_within(c.controller.drives_timeout, 0.01, 1.0));
  FUZZ_CHECK(seconds_within(c.controller.cup_timeout, 0.05, 10.0));
  FUZZ_CHECK(within(c.robot.max_motor_rpm, 1.0, 20000.0));
  FUZZ_CHECK(within(c.controller.model.wheel_radius_m, 0.01, 0.5));
  FUZZ_CHECK(within(c.controller.model.base_radius_m, 0.05, 1.0));
  FUZZ_CHECK(seconds_within(c.drives.sdo_timeout, 0.005, 5.0));
  FUZZ_CHECK(seconds_within(c.drives.boot_timeout, 0.1, 60.0));
  FUZZ_CHECK(c.drives.sdo_attempts >= 1 && c.drives.sdo_attempts <= 10);
  for (std::uint8_t id : c.drives.node_ids) {
    FUZZ_CHECK(id >= 1 && id <= 127);
  }
  FUZZ_CHECK(c.drives.master_node_id >= 1 && c.drives.master_node_id <= 127);
  FUZZ_CHECK(c.can.max_frames_per_read >= 1 && c.can.max_frames_per_read <= 1024);
}

// Values derived from others once the document parsed (a syntax error returns the plain defaults).
void check_derived(const cfg::Config& c) {
  FUZZ_CHECK(c.drives.max_motor_rpm == c.robot.max_motor_rpm);
  FUZZ_CHECK(c.controller.model.max_motor_rpm == c.robot.max_motor_rpm);
  FUZZ_CHECK(c.controller.game.approach_distance_m >= c.controller.envelope.min_person_distance_m);
  FUZZ_CHECK(c.laser.backoff_initial == c.devices.reopen_initial &&
             c.laser.backoff_max == c.devices.reopen_max);
}

void check_accepted(const cfg::Config& c) {
  const auto& ids = c.drives.node_ids;
  FUZZ_CHECK(ids[0] != ids[1] && ids[0] != ids[2] && ids[1] != ids[2]);
  for (std::uint8_t id : ids) {
    FUZZ_CHECK(id != c.drives.master_node_id);
  }
  FUZZ_CHECK(c.devices.reopen_initial <= c.devices.reopen_max);
}

// The values compared after the round trip: enough to see a key lost or read differently.
bool same_values(const cfg::Config& a, const cfg::Config& b) {
  return a.loop.rate_hz == b.loop.rate_hz && a.loop.realtime == b.loop.realtime &&
         a.log.level == b.log.level && a.robot.model == b.robot.model &&
         a.robot.max_motor_rpm == b.robot.max_motor_rpm &&
         a.controller.limits.max_linear_speed == b.controller.limits.max_linear_speed &&
         a.controller.limits.max_linear_accel == b.controller.limits.max_linear_accel &&
         a.controller.drives_timeout == b.controller.drives_timeout &&
         a.drives.node_ids == b.drives.node_ids && a.can.interface == b.can.interface &&
         a.control.socket == b.control.socket && a.store.database.path == b.store.database.path &&
         a.leg_model == b.leg_model;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const cfg::LoadResult result = cfg::load_config_text(text, "fuzz.toml");

  std::size_t lines = 1;
  for (char ch : text) {
    lines += ch == '\n' ? 1U : 0U;
  }
  for (const cfg::ConfigError& e : result.errors) {
    FUZZ_CHECK(!e.key.empty() && !e.message.empty());
    FUZZ_CHECK(e.line <= lines);
    FUZZ_CHECK(!cfg::format_error("fuzz.toml", e).empty());
  }
  check_limits(result.config);
  if (result.ok()) {
    check_accepted(result.config);
  }

  // Round trip through toml++'s printer: only for documents that parse.
  toml::table root;
  std::vector<cfg::ConfigError> syntax;
  if (!cfg::parse_document(text, "fuzz.toml", root, syntax)) {
    FUZZ_CHECK(!result.ok());
    return 0;
  }
  check_derived(result.config);
  std::ostringstream printed;
  printed << root;
  const cfg::LoadResult again = cfg::load_config_text(printed.str(), "printed.toml");
  FUZZ_CHECK(again.ok() == result.ok());
  FUZZ_CHECK(again.errors.size() == result.errors.size());
  if (result.ok()) {
    FUZZ_CHECK(same_values(result.config, again.config));
  }
  return 0;
}
