#include <gtest/gtest.h>

#include <algorithm>

#include "app/config/config.hpp"

namespace robogame::config {
namespace {

bool has_error(const LoadResult& r, std::string_view key, std::string_view fragment) {
  return std::any_of(r.errors.begin(), r.errors.end(), [&](const ConfigError& e) {
    return e.key == key && e.message.find(fragment) != std::string::npos;
  });
}

TEST(Config, ShippedFileIsValid) {
  const LoadResult r = load_config_file(ROBOGAME_SHIPPED_CONFIG);
  for (const auto& e : r.errors) {
    ADD_FAILURE() << format_error("robogame.toml", e);
  }
  EXPECT_DOUBLE_EQ(r.config.loop.rate_hz, 50.0);
  EXPECT_EQ(r.config.robot.model, "robotino3");
}

TEST(Config, EmptyTextGivesDefaults) {
  const LoadResult r = load_config_text("", "empty");
  EXPECT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r.config.loop.rate_hz, LoopConfig{}.rate_hz);
}

TEST(Config, ReportsEveryErrorNotOnlyTheFirst) {
  const LoadResult r = load_config_text(R"(
[loop]
rate_hz = true
health_interval_s = 0.0
[log]
level = "loud"
[safety]
laser_timeout_s = 7
[extra]
x = 1
)",
                                        "t");
  EXPECT_EQ(r.errors.size(), 5U);
  EXPECT_TRUE(has_error(r, "loop.rate_hz", "expected a number, got a boolean"));
  EXPECT_TRUE(has_error(r, "loop.health_interval_s", "out of range"));
  EXPECT_TRUE(has_error(r, "log.level", "\"loud\" is not allowed"));
  EXPECT_TRUE(has_error(r, "safety.laser_timeout_s", "out of range: allowed 0.05 to 2"));
  EXPECT_TRUE(has_error(r, "extra", "unknown key"));
  // Bad values fall back to defaults, so the rest of the configuration is still usable.
  EXPECT_DOUBLE_EQ(r.config.loop.rate_hz, LoopConfig{}.rate_hz);
}

TEST(Config, ErrorsCarryLineNumbers) {
  const LoadResult r = load_config_text("[loop]\n\nrate_hz = -3\n", "t");
  ASSERT_EQ(r.errors.size(), 1U);
  EXPECT_EQ(r.errors[0].line, 3U);
  EXPECT_EQ(format_error("f.toml", r.errors[0]),
            "f.toml:3: loop.rate_hz: -3 is out of range: allowed 1 to 1000");
}

TEST(Config, UnknownNestedKeyIsNamedWithFullPath) {
  const LoadResult r = load_config_text("[robot]\nmodel = \"robotino2\"\n[robot.extra]\nspeed = 2\n", "t");
  EXPECT_TRUE(has_error(r, "robot.extra", "unknown key"));
}

TEST(Config, RobotPresetAndOverride) {
  const LoadResult r = load_config_text("[robot]\nmodel = \"robotino2\"\nwheel_radius_m = 0.04\n", "t");
  ASSERT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r.config.robot.base_radius_m, 0.13);
  EXPECT_DOUBLE_EQ(r.config.robot.gear_ratio, 16.0);
  EXPECT_DOUBLE_EQ(r.config.robot.wheel_radius_m, 0.04);
}

TEST(Config, SyntaxErrorIsReported) {
  const LoadResult r = load_config_text("[loop\nrate_hz = 3\n", "t");
  ASSERT_EQ(r.errors.size(), 1U);
  EXPECT_EQ(r.errors[0].key, "<syntax>");
  EXPECT_EQ(r.errors[0].line, 1U);
}

TEST(Config, IntegerWhereNumberExpectedIsAccepted) {
  const LoadResult r = load_config_text("[loop]\nrate_hz = 100\n", "t");
  ASSERT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r.config.loop.rate_hz, 100.0);
}

}  // namespace
}  // namespace robogame::config

namespace robogame::config {
namespace {

TEST(Config, LaserSectionIsRead) {
  const LoadResult r = load_config_text(
      "[laser]\ndevice = \"/dev/serial/by-id/urg\"\ncluster = 3\nscan_timeout_s = 0.5\nbackoff_max_s = 2.0\n",
      "t");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.config.laser.device, "/dev/serial/by-id/urg");
  EXPECT_EQ(r.config.laser.cluster, 3);
  EXPECT_EQ(r.config.laser.scan_timeout, core::from_seconds(0.5));
  EXPECT_EQ(r.config.laser.backoff_max, core::from_seconds(2.0));
  EXPECT_FALSE(load_config_text("[laser]\ncluster = 0\n", "t").ok());
  EXPECT_FALSE(load_config_text("[laser]\nbackoff_initial_s = 2.0\nbackoff_max_s = 1.0\n", "t").ok());
}

}  // namespace
}  // namespace robogame::config
