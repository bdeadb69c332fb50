#include <gtest/gtest.h>

#include "app/config/config.hpp"
#include "app/robogame-rig/rig/rig_config.hpp"
#include "firmware/core/angles.hpp"
#include "test/support/config_errors.hpp"

namespace robogame::rig {
namespace {

using test::has_error;

TEST(RigConfig, ShippedFileIsValidAndPathsFollowTheDirectory) {
  const RigConfigResult r = load_rig_config(ROBOGAME_SHIPPED_RIG_CONFIG);
  ASSERT_TRUE(r.ok()) << (r.errors.empty() ? "" : config::format_error("rig.toml", r.errors.front()));
  EXPECT_EQ(r.params.dir, "/tmp/robogame-rig");
  EXPECT_EQ(r.params.can_socket(), "/tmp/robogame-rig/can0.sock");
  EXPECT_EQ(r.params.ready_file, "/tmp/robogame-rig/ready");
  EXPECT_EQ(r.params.service_config, "/tmp/robogame-rig/robogame.toml");
  EXPECT_EQ(r.params.store_path, "/tmp/robogame-rig/robogame.db");
  EXPECT_DOUBLE_EQ(r.params.envelope.max_speed_mps, 0.6);
}

TEST(RigConfig, EveryProblemIsNamedWithItsKeyAndLine) {
  const RigConfigResult r = parse_rig_config(
      "[rig]\n"
      "tick_s = 5.0\n"
      "player = \"expert\"\n"
      "colour = \"red\"\n"
      "[envelope]\n"
      "max_speed_mps = \"fast\"\n",
      "bad.toml");
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has_error(r, "rig.dir", "required"));
  EXPECT_TRUE(has_error(r, "rig.tick_s", ""));
  EXPECT_TRUE(has_error(r, "rig.player", "skilled"));
  EXPECT_TRUE(has_error(r, "rig.colour", "unknown"));
  EXPECT_TRUE(has_error(r, "envelope.max_speed_mps", ""));
  EXPECT_EQ(r.errors.size(), 5U);
  for (const config::ConfigError& e : r.errors) {
    if (e.key == "rig.colour") {
      EXPECT_EQ(e.line, 4U);
    }
  }
}

TEST(RigConfig, RelativeOrOverlongDirectoryIsRefused) {
  EXPECT_TRUE(has_error(parse_rig_config("[rig]\ndir = \"dev\"\n", "x"), "rig.dir", "absolute"));
  const std::string long_dir = "/" + std::string(100, 'a');
  EXPECT_TRUE(has_error(parse_rig_config("[rig]\ndir = \"" + long_dir + "\"\n", "x"), "rig.dir", "too long"));
  EXPECT_TRUE(has_error(parse_rig_config("[rig\n", "x"), "<syntax>", ""));
}

TEST(RigConfig, ServiceConfigurationPointsAtTheRigsDevicesAndIsValidForTheService) {
  RigConfigResult r = parse_rig_config(
      "[rig]\ndir = \"/tmp/rig x\"\n[service]\nrate_hz = 40\ncan_log = \"/tmp/can.log.candump\"\n", "x");
  ASSERT_TRUE(r.ok());
  const std::string text = service_config_text(r.params);
  const config::LoadResult service = config::load_config_text(text, "service.toml");
  ASSERT_TRUE(service.ok()) << config::format_error("service.toml", service.errors.front()) << "\n" << text;
  EXPECT_EQ(service.config.can.interface, "unix:/tmp/rig x/can0.sock");
  EXPECT_EQ(service.config.can.log_path, "/tmp/can.log.candump");
  EXPECT_EQ(service.config.laser.device, "/tmp/rig x/laser");
  EXPECT_EQ(service.config.cup.source, "fifo:/tmp/rig x/cup.fifo");
  EXPECT_TRUE(service.config.cup.rig_initial_active);
  EXPECT_DOUBLE_EQ(service.config.loop.rate_hz, 40.0);
  EXPECT_EQ(service.config.store.database.path, "/tmp/rig x/robogame.db");
  // The service's loop thread runs real time on the rig by default, at a low priority.
  EXPECT_TRUE(service.config.loop.realtime);
  EXPECT_EQ(service.config.loop.realtime_priority, 10);
  const RigConfigResult off = parse_rig_config(
      "[rig]\ndir = \"/tmp/rig\"\n[service]\nrealtime = false\nrealtime_priority = 30\n", "x");
  ASSERT_TRUE(off.ok());
  const config::LoadResult plain = config::load_config_text(service_config_text(off.params), "service.toml");
  ASSERT_TRUE(plain.ok());
  EXPECT_FALSE(plain.config.loop.realtime);
  EXPECT_EQ(plain.config.loop.realtime_priority, 30);
  EXPECT_TRUE(
      has_error(parse_rig_config("[rig]\ndir = \"/tmp/rig\"\n[service]\nrealtime_priority = 0\n", "x"),
                "service.realtime_priority", ""));
}

TEST(RigConfig, TheServiceSeesTheWorldFromWhereTheRigsLaserIs) {
  // The shipped file mounts the laser in front of the centre; the service's perception must use that mount.
  const RigConfigResult shipped = load_rig_config(ROBOGAME_SHIPPED_RIG_CONFIG);
  ASSERT_TRUE(shipped.ok());
  EXPECT_GT(shipped.params.robot.laser_x_m, 0.0);
  const RigConfigResult r = parse_rig_config(
      "[rig]\ndir = \"/tmp/rig\"\n[robot]\nmodel = \"robotino2\"\nradius_m = 0.2\nlaser_x_m = 0.13\n"
      "laser_y_m = -0.02\nlaser_heading_deg = 7.5\n",
      "x");
  ASSERT_TRUE(r.ok()) << config::format_error("x", r.errors.front());
  const config::LoadResult service = config::load_config_text(service_config_text(r.params), "service.toml");
  ASSERT_TRUE(service.ok()) << config::format_error("service.toml", service.errors.front());
  const core::Pose2& mount = service.config.controller.perception.laser_mount;
  EXPECT_DOUBLE_EQ(mount.position.x, 0.13);
  EXPECT_DOUBLE_EQ(mount.position.y, -0.02);
  EXPECT_NEAR(mount.heading, 7.5 * core::kPi / 180.0, 1e-12);
  // The kinematics the rig turns wheel speeds into motion with are the service's.
  const motion::OmniModel& model = service.config.controller.model;
  EXPECT_EQ(service.config.robot.model, "robotino2");
  EXPECT_DOUBLE_EQ(model.base_radius_m, r.params.robot.kinematics.base_radius_m);
  EXPECT_DOUBLE_EQ(model.wheel_radius_m, r.params.robot.kinematics.wheel_radius_m);
  EXPECT_DOUBLE_EQ(model.gear_ratio, r.params.robot.kinematics.gear_ratio);
  EXPECT_DOUBLE_EQ(model.encoder_ticks_per_rev, r.params.robot.kinematics.encoder_ticks_per_rev);
  EXPECT_DOUBLE_EQ(service.config.controller.envelope.robot_radius_m, 0.2);
  EXPECT_TRUE(has_error(parse_rig_config("[rig]\ndir = \"/tmp/rig\"\n[robot]\nlaser_x_m = 3\n", "x"),
                        "robot.laser_x_m", ""));
}

}  // namespace
}  // namespace robogame::rig
