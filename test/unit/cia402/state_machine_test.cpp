#include <gtest/gtest.h>

#include <array>

#include "firmware/protocol/cia402/cia402.hpp"

namespace robogame::protocol::cia402 {
namespace {

TEST(Cia402Statusword, EveryRowOfTheTable) {
  // Hand-written statuswords with unrelated bits (voltage 4, warning 7, remote 9, target reached 10) set.
  EXPECT_EQ(decode_statusword(0x0000), DriveState::kNotReadyToSwitchOn);
  EXPECT_EQ(decode_statusword(0x0620), DriveState::kNotReadyToSwitchOn);  // bit 5 is don't care here
  EXPECT_EQ(decode_statusword(0x0040), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(decode_statusword(0x0260), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(decode_statusword(0x0231), DriveState::kReadyToSwitchOn);
  EXPECT_EQ(decode_statusword(0x0233), DriveState::kSwitchedOn);
  EXPECT_EQ(decode_statusword(0x0637), DriveState::kOperationEnabled);
  EXPECT_EQ(decode_statusword(0x02B7), DriveState::kOperationEnabled);  // with a warning
  EXPECT_EQ(decode_statusword(0x0217), DriveState::kQuickStopActive);
  EXPECT_EQ(decode_statusword(0x021F), DriveState::kFaultReactionActive);
  EXPECT_EQ(decode_statusword(0x0218), DriveState::kFault);
  EXPECT_EQ(decode_statusword(0x0238), DriveState::kFault);
  EXPECT_EQ(decode_statusword(0x0001), DriveState::kUnknown);  // ready bit without quick stop / disabled bits
}

TEST(Cia402Statusword, EncodeIsDecodedBack) {
  for (auto s : {DriveState::kNotReadyToSwitchOn, DriveState::kSwitchOnDisabled, DriveState::kReadyToSwitchOn,
                 DriveState::kSwitchedOn, DriveState::kOperationEnabled, DriveState::kQuickStopActive,
                 DriveState::kFaultReactionActive, DriveState::kFault}) {
    EXPECT_EQ(decode_statusword(encode_statusword(s)), s) << drive_state_name(s);
  }
}

TEST(Cia402Controlword, CommandsOfTheTable) {
  EXPECT_EQ(decode_controlword(0x0006, 0), Command::kShutdown);
  EXPECT_EQ(decode_controlword(0x000E, 0), Command::kShutdown);  // bit 3 is don't care for shutdown
  EXPECT_EQ(decode_controlword(0x0007, 0), Command::kSwitchOn);
  EXPECT_EQ(decode_controlword(0x000F, 0), Command::kEnableOperation);
  EXPECT_EQ(decode_controlword(0x010F, 0), Command::kEnableOperation);  // halt does not change the state
  EXPECT_EQ(decode_controlword(0x0000, 0), Command::kDisableVoltage);
  EXPECT_EQ(decode_controlword(0x000D, 0), Command::kDisableVoltage);
  EXPECT_EQ(decode_controlword(0x0002, 0), Command::kQuickStop);
  EXPECT_EQ(decode_controlword(0x000B, 0), Command::kQuickStop);
  EXPECT_EQ(decode_controlword(0x0080, 0x0000), Command::kFaultReset);
  EXPECT_EQ(decode_controlword(0x0080, 0x0080), Command::kNone);  // no edge, no reset
}

TEST(Cia402Transitions, CommandDrivenTransitions) {
  using S = DriveState;
  using C = Command;
  EXPECT_EQ(device_transition(S::kSwitchOnDisabled, C::kShutdown, 2), S::kReadyToSwitchOn);
  EXPECT_EQ(device_transition(S::kSwitchOnDisabled, C::kEnableOperation, 2), S::kSwitchOnDisabled);
  EXPECT_EQ(device_transition(S::kReadyToSwitchOn, C::kSwitchOn, 2), S::kSwitchedOn);
  EXPECT_EQ(device_transition(S::kSwitchedOn, C::kEnableOperation, 2), S::kOperationEnabled);
  EXPECT_EQ(device_transition(S::kOperationEnabled, C::kQuickStop, 2), S::kQuickStopActive);
  EXPECT_EQ(device_transition(S::kOperationEnabled, C::kSwitchOn, 2), S::kSwitchedOn);
  EXPECT_EQ(device_transition(S::kOperationEnabled, C::kShutdown, 2), S::kReadyToSwitchOn);
  EXPECT_EQ(device_transition(S::kOperationEnabled, C::kDisableVoltage, 2), S::kSwitchOnDisabled);
  EXPECT_EQ(device_transition(S::kQuickStopActive, C::kDisableVoltage, 2), S::kSwitchOnDisabled);
  EXPECT_EQ(device_transition(S::kQuickStopActive, C::kEnableOperation, 2), S::kQuickStopActive);
  EXPECT_EQ(device_transition(S::kQuickStopActive, C::kEnableOperation, 6), S::kOperationEnabled);
  EXPECT_EQ(device_transition(S::kFault, C::kEnableOperation, 2), S::kFault);
  EXPECT_EQ(device_transition(S::kFault, C::kFaultReset, 2), S::kSwitchOnDisabled);
}

// The device's automatic transitions, as an emulated drive makes them between cycles.
DriveState settle(DriveState s) {
  switch (s) {
    case DriveState::kNotReadyToSwitchOn:
      return DriveState::kSwitchOnDisabled;
    case DriveState::kFaultReactionActive:
      return DriveState::kFault;
    default:
      return s;
  }
}

TEST(Cia402EnableSequence, ReachesOperationEnabledFromEveryState) {
  for (std::int16_t option : {std::int16_t{2}, std::int16_t{6}}) {
    for (auto start : {DriveState::kNotReadyToSwitchOn, DriveState::kSwitchOnDisabled,
                       DriveState::kReadyToSwitchOn, DriveState::kSwitchedOn, DriveState::kOperationEnabled,
                       DriveState::kQuickStopActive, DriveState::kFaultReactionActive, DriveState::kFault}) {
      DriveState s = start;
      std::uint16_t previous_cw = 0x0080;  // worst case for a fault: bit 7 already high
      std::uint16_t drive_previous = previous_cw;
      int cycles = 0;
      while (s != DriveState::kOperationEnabled && cycles < 10) {
        // The master reads the state from the statusword, as it would from TPDO1.
        const DriveState seen = decode_statusword(encode_statusword(s));
        const std::uint16_t cw = controlword_toward_enabled(seen, previous_cw);
        s = settle(device_transition(s, decode_controlword(cw, drive_previous), option));
        drive_previous = cw;
        previous_cw = cw;
        ++cycles;
      }
      EXPECT_EQ(s, DriveState::kOperationEnabled)
          << "from " << drive_state_name(start) << " option " << option;
      EXPECT_LE(cycles, 6) << "from " << drive_state_name(start);
    }
  }
}

TEST(Cia402EnableSequence, TheDocumentedStepsFromSwitchOnDisabled) {
  // 0x06 -> ready to switch on, 0x07 -> switched on, 0x0F -> operation enabled (facts.md section 6).
  EXPECT_EQ(controlword_toward_enabled(DriveState::kSwitchOnDisabled, 0), 0x06);
  EXPECT_EQ(controlword_toward_enabled(DriveState::kReadyToSwitchOn, 0x06), 0x07);
  EXPECT_EQ(controlword_toward_enabled(DriveState::kSwitchedOn, 0x07), 0x0F);
  EXPECT_EQ(controlword_toward_enabled(DriveState::kOperationEnabled, 0x0F), 0x0F);
}

TEST(Cia402EnableSequence, FaultResetIsARisingEdgeOfBit7) {
  EXPECT_EQ(controlword_toward_enabled(DriveState::kFault, 0x000F), 0x80);
  EXPECT_EQ(controlword_toward_enabled(DriveState::kFault, 0x0080), 0x00);  // drop it so it can rise again
  // A drive that ignores the first reset still sees a new edge every second cycle.
  std::uint16_t cw = 0x0F;
  int edges = 0;
  for (int i = 0; i < 6; ++i) {
    const std::uint16_t next = controlword_toward_enabled(DriveState::kFault, cw);
    edges += decode_controlword(next, cw) == Command::kFaultReset ? 1 : 0;
    cw = next;
  }
  EXPECT_EQ(edges, 3);
}

}  // namespace
}  // namespace robogame::protocol::cia402
