#include <gtest/gtest.h>

#include "app/robogame-rig/rig/rig_command.hpp"

namespace robogame::rig {
namespace {

TEST(RigCommand, EveryCommandParses) {
  struct Case {
    const char* line;
    CommandKind kind;
    int drive;
    std::int64_t value;
  };
  const Case cases[] = {
      {"laser unplug", CommandKind::kLaserUnplug, 0, 0},
      {"  laser replug \r", CommandKind::kLaserReplug, 0, 0},
      {"laser garbage", CommandKind::kLaserGarbage, 0, 0},
      {"laser stall 400", CommandKind::kLaserStall, 0, 400},
      {"drive 2 heartbeat-off", CommandKind::kDriveHeartbeatOff, 2, 0},
      {"drive 2 heartbeat-on", CommandKind::kDriveHeartbeatOn, 2, 0},
      {"drive 3 silent", CommandKind::kDriveSilent, 3, 0},
      {"drive 1 ok", CommandKind::kDriveOk, 1, 0},
      {"drive 1 fault", CommandKind::kDriveFault, 1, 0},
      {"bus-off", CommandKind::kBusOff, 0, 0},
      {"bus-on", CommandKind::kBusOn, 0, 0},
      {"cup bounce", CommandKind::kCupBounce, 0, 30},
      {"cup bounce 12", CommandKind::kCupBounce, 0, 12},
      {"cup steady", CommandKind::kCupSteady, 0, 0},
      {"head unplug", CommandKind::kHeadUnplug, 0, 0},
      {"head replug", CommandKind::kHeadReplug, 0, 0},
      {"status", CommandKind::kStatus, 0, 0},
      {"quit", CommandKind::kQuit, 0, 0},
  };
  for (const Case& c : cases) {
    const ParsedCommand p = parse_rig_command(c.line);
    ASSERT_TRUE(p.ok) << c.line << ": " << p.error;
    EXPECT_EQ(p.command.kind, c.kind) << c.line;
    EXPECT_EQ(p.command.drive, c.drive) << c.line;
    EXPECT_EQ(p.command.value, c.value) << c.line;
  }
  const ParsedCommand mark = parse_rig_command("mark  phase two  ");
  ASSERT_TRUE(mark.ok);
  EXPECT_EQ(mark.command.text, "phase two");
}

TEST(RigCommand, BadLinesAreRefusedWithTheReason) {
  struct Case {
    const char* line;
    const char* says;
  };
  const Case cases[] = {
      {"", "empty"},
      {"reboot", "unknown command 'reboot'"},
      {"laser", "laser unplug"},
      {"laser stall", "laser unplug"},
      {"laser stall -5", "milliseconds"},
      {"laser stall 5x", "milliseconds"},
      {"drive 4 silent", "N from 1 to 3"},
      {"drive two silent", "N from 1 to 3"},
      {"drive 1 explode", "unknown action 'explode'"},
      {"cup bounce 0", "milliseconds"},
      {"cup wobble", "cup bounce"},
      {"bus-off now", "takes no argument"},
  };
  for (const Case& c : cases) {
    const ParsedCommand p = parse_rig_command(c.line);
    EXPECT_FALSE(p.ok) << c.line;
    EXPECT_NE(p.error.find(c.says), std::string::npos) << c.line << " -> " << p.error;
  }
}

}  // namespace
}  // namespace robogame::rig
