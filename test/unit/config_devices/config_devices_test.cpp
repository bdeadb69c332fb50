// The [can], [drives], [cup] and [head] sections of the configuration.
#include <gtest/gtest.h>

#include "app/config/config.hpp"
#include "test/support/config_errors.hpp"

namespace robogame::config {
namespace {

using test::expect_no_errors;
using test::has_error;

TEST(ConfigDevices, DefaultsAreTheModulesOwn) {
  const LoadResult r = load_config_text("", "empty");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.config.can.interface, "can0");
  EXPECT_EQ(r.config.drives.node_ids, (std::array<std::uint8_t, 3>{1, 2, 3}));
  EXPECT_EQ(r.config.drives.drive_consumer_ms, hal::drive::DriveParams{}.drive_consumer_ms);
  EXPECT_DOUBLE_EQ(r.config.drives.max_motor_rpm, r.config.robot.max_motor_rpm);
  EXPECT_EQ(r.config.cup.monitor.burst_gap, std::chrono::milliseconds(20));
  EXPECT_EQ(r.config.cup.bias, hal::gpio::Bias::kPullUp);
}

TEST(ConfigDevices, ReadsEveryKindOfKey) {
  const LoadResult r = load_config_text(R"(
[can]
interface = "unix:/run/robogame-rig/can0"
log = "/tmp/can.log"
[drives]
node_id_1 = 4
node_id_2 = 5
node_id_3 = 6
mapping = "check"
map_position = false
sdo_timeout_s = 0.25
[cup]
source = "fifo:/run/robogame-rig/cup"
line = "cup-switch"
bias = "pull-down"
burst_gap_ms = 35
)",
                                        "devices");
  expect_no_errors(r, "devices");
  EXPECT_EQ(r.config.can.interface, "unix:/run/robogame-rig/can0");
  EXPECT_EQ(r.config.can.log_path, "/tmp/can.log");
  EXPECT_EQ(r.config.drives.node_ids, (std::array<std::uint8_t, 3>{4, 5, 6}));
  EXPECT_EQ(r.config.drives.mapping, hal::drive::MappingMode::kCheck);
  EXPECT_FALSE(r.config.drives.map_position);
  EXPECT_EQ(r.config.drives.sdo_timeout, std::chrono::milliseconds(250));
  EXPECT_EQ(r.config.cup.source, "fifo:/run/robogame-rig/cup");
  EXPECT_EQ(r.config.cup.line, "cup-switch");
  EXPECT_EQ(r.config.cup.bias, hal::gpio::Bias::kPullDown);
  EXPECT_EQ(r.config.cup.monitor.burst_gap, std::chrono::milliseconds(35));
}

TEST(ConfigDevices, NamesEachBadKey) {
  const LoadResult r = load_config_text(R"(
[can]
interface = ""
[drives]
node_id_1 = 2
node_id_2 = 2
node_id_3 = 200
master_node_id = 2
drive_heartbeat_ms = 200
heartbeat_timeout_s = 0.1
mapping = "guess"
[cup]
source = "serial"
bias = "up"
burst_gap_ms = 0
)",
                                        "bad");
  EXPECT_TRUE(has_error(r, "can.interface", "SocketCAN")) << r.errors.size();
  EXPECT_TRUE(has_error(r, "drives.node_id_2", "node_id_1"));
  EXPECT_TRUE(has_error(r, "drives.node_id_3", ""));
  EXPECT_TRUE(has_error(r, "drives.master_node_id", "node_id_1"));
  EXPECT_TRUE(has_error(r, "drives.heartbeat_timeout_s", "drive_heartbeat_ms"));
  EXPECT_TRUE(has_error(r, "drives.mapping", ""));
  EXPECT_TRUE(has_error(r, "cup.source", "fifo:"));
  EXPECT_TRUE(has_error(r, "cup.bias", ""));
  EXPECT_TRUE(has_error(r, "cup.burst_gap_ms", ""));
}

// One judge per fact: the cup's level is settled by the game's cup_settle_s alone; a file that still sets
// the hal's debounce is told where the one threshold is.
TEST(ConfigDevices, TheCupDebounceIsRefusedNamingTheCoresSettleTime) {
  const LoadResult old = load_config_text("[cup]\ndebounce_ms = 20\n", "t");
  ASSERT_EQ(old.errors.size(), 1U);
  EXPECT_EQ(old.errors[0].key, "cup.debounce_ms");
  EXPECT_NE(old.errors[0].message.find("[game] cup_settle_s"), std::string::npos) << old.errors[0].message;
}

TEST(ConfigDevices, TheHeadSectionIsReadAndChecked) {
  const LoadResult defaults = load_config_text("", "empty");
  ASSERT_TRUE(defaults.ok());
  EXPECT_TRUE(defaults.config.head.enabled);
  EXPECT_EQ(defaults.config.head.device, "/dev/i2c-1");
  EXPECT_EQ(defaults.config.head.address, 0x70);
  EXPECT_EQ(defaults.config.head.brightness, 8);
  EXPECT_EQ(defaults.config.head.frames, "");

  const LoadResult r = load_config_text(R"(
[head]
enabled = false
device = "unix:/tmp/rig/head.sock"
address = 0x73
brightness = 15
frames = "/etc/robogame/face.txt"
)",
                                        "head");
  expect_no_errors(r, "head");
  EXPECT_FALSE(r.config.head.enabled);
  EXPECT_EQ(r.config.head.device, "unix:/tmp/rig/head.sock");
  EXPECT_EQ(r.config.head.address, 0x73);
  EXPECT_EQ(r.config.head.brightness, 15);
  EXPECT_EQ(r.config.head.frames, "/etc/robogame/face.txt");

  const LoadResult bad = load_config_text(R"(
[head]
device = ""
address = 0x20
brightness = 16
eyes = 2
)",
                                          "bad");
  EXPECT_TRUE(has_error(bad, "head.device", "i2c-dev"));
  EXPECT_TRUE(has_error(bad, "head.address", ""));
  EXPECT_TRUE(has_error(bad, "head.brightness", ""));
  EXPECT_TRUE(has_error(bad, "head.eyes", "unknown"));
  EXPECT_EQ(bad.errors.size(), 4U);
}

}  // namespace
}  // namespace robogame::config
