#include "firmware/protocol/cia402/cia402.hpp"

#include "firmware/protocol/cia402/cia301.hpp"

namespace robogame::protocol::cia402 {

using cia301::get_u16;
using cia301::get_u32;
using cia301::put_u16;
using cia301::put_u32;

const char* drive_state_name(DriveState state) {
  switch (state) {
    case DriveState::kNotReadyToSwitchOn:
      return "not ready to switch on";
    case DriveState::kSwitchOnDisabled:
      return "switch on disabled";
    case DriveState::kReadyToSwitchOn:
      return "ready to switch on";
    case DriveState::kSwitchedOn:
      return "switched on";
    case DriveState::kOperationEnabled:
      return "operation enabled";
    case DriveState::kQuickStopActive:
      return "quick stop active";
    case DriveState::kFaultReactionActive:
      return "fault reaction active";
    case DriveState::kFault:
      return "fault";
    case DriveState::kUnknown:
      break;
  }
  return "unknown";
}

DriveState decode_statusword(std::uint16_t sw) {
  // Rows of the CiA 402 statusword table; the 0x4F rows first, as they leave bit 5 open.
  switch (sw & 0x4F) {
    case 0x00:
      return DriveState::kNotReadyToSwitchOn;
    case 0x40:
      return DriveState::kSwitchOnDisabled;
    case 0x0F:
      return DriveState::kFaultReactionActive;
    case 0x08:
      return DriveState::kFault;
    default:
      break;
  }
  switch (sw & 0x6F) {
    case 0x21:
      return DriveState::kReadyToSwitchOn;
    case 0x23:
      return DriveState::kSwitchedOn;
    case 0x27:
      return DriveState::kOperationEnabled;
    case 0x07:
      return DriveState::kQuickStopActive;
    default:
      return DriveState::kUnknown;
  }
}

std::uint16_t encode_statusword(DriveState state) {
  constexpr std::uint16_t kVoltage = 1U << 4;
  switch (state) {
    case DriveState::kNotReadyToSwitchOn:
      return 0x00;
    case DriveState::kSwitchOnDisabled:
      return 0x40;
    case DriveState::kReadyToSwitchOn:
      return 0x21 | kVoltage;
    case DriveState::kSwitchedOn:
      return 0x23 | kVoltage;
    case DriveState::kOperationEnabled:
      return 0x27 | kVoltage;
    case DriveState::kQuickStopActive:
      return 0x07 | kVoltage;
    case DriveState::kFaultReactionActive:
      return 0x0F | kVoltage;
    case DriveState::kFault:
      return 0x08;
    case DriveState::kUnknown:
      break;
  }
  return 0;
}

std::uint16_t controlword_toward_enabled(DriveState state, std::uint16_t previous) {
  switch (state) {
    case DriveState::kSwitchOnDisabled:
      return controlword::kShutdown;
    case DriveState::kReadyToSwitchOn:
      return controlword::kSwitchOn;
    case DriveState::kSwitchedOn:
    case DriveState::kOperationEnabled:
      return controlword::kEnableOperation;
    case DriveState::kFault:
      // A fault reset acts on the rising edge of bit 7: after a cycle with the bit set, drop it once.
      return (previous & controlword::kFaultReset) != 0 ? controlword::kDisableVoltage
                                                        : controlword::kFaultReset;
    case DriveState::kQuickStopActive:
      // Disable voltage leads to switch on disabled whatever the quick stop option (transition 12).
    case DriveState::kNotReadyToSwitchOn:
    case DriveState::kFaultReactionActive:
    case DriveState::kUnknown:
      break;
  }
  return controlword::kDisableVoltage;
}

Command decode_controlword(std::uint16_t cw, std::uint16_t previous) {
  const bool reset_now = (cw & controlword::kFaultReset) != 0;
  const bool reset_before = (previous & controlword::kFaultReset) != 0;
  if (reset_now) {
    return reset_before ? Command::kNone : Command::kFaultReset;
  }
  if ((cw & 0x02) == 0) {
    return Command::kDisableVoltage;
  }
  if ((cw & 0x06) == 0x02) {
    return Command::kQuickStop;
  }
  if ((cw & 0x07) == 0x06) {
    return Command::kShutdown;
  }
  // Bits 0..2 are all set here: bit 3 tells switch on (or disable operation) from enable operation.
  return (cw & 0x08) != 0 ? Command::kEnableOperation : Command::kSwitchOn;
}

DriveState device_transition(DriveState state, Command command, std::int16_t quick_stop_option) {
  using S = DriveState;
  using C = Command;
  switch (state) {
    case S::kSwitchOnDisabled:
      return command == C::kShutdown ? S::kReadyToSwitchOn : state;  // 2
    case S::kReadyToSwitchOn:
      if (command == C::kSwitchOn) {
        return S::kSwitchedOn;  // 3
      }
      if (command == C::kEnableOperation) {
        return S::kOperationEnabled;  // 3 + 4 ("switch on + enable operation")
      }
      if (command == C::kDisableVoltage || command == C::kQuickStop) {
        return S::kSwitchOnDisabled;  // 7
      }
      return state;
    case S::kSwitchedOn:
      if (command == C::kEnableOperation) {
        return S::kOperationEnabled;  // 4
      }
      if (command == C::kShutdown) {
        return S::kReadyToSwitchOn;  // 6
      }
      if (command == C::kDisableVoltage || command == C::kQuickStop) {
        return S::kSwitchOnDisabled;  // 10
      }
      return state;
    case S::kOperationEnabled:
      switch (command) {
        case C::kSwitchOn:
          return S::kSwitchedOn;  // 5
        case C::kShutdown:
          return S::kReadyToSwitchOn;  // 8
        case C::kDisableVoltage:
          return S::kSwitchOnDisabled;  // 9
        case C::kQuickStop:
          return S::kQuickStopActive;  // 11
        default:
          return state;
      }
    case S::kQuickStopActive:
      if (command == C::kDisableVoltage) {
        return S::kSwitchOnDisabled;  // 12
      }
      if (command == C::kEnableOperation && quick_stop_option >= 5 && quick_stop_option <= 8) {
        return S::kOperationEnabled;  // 16
      }
      return state;
    case S::kFault:
      return command == C::kFaultReset ? S::kSwitchOnDisabled : state;  // 15
    case S::kNotReadyToSwitchOn:
    case S::kFaultReactionActive:
    case S::kUnknown:
      break;
  }
  return state;
}

CanFrame encode_rpdo1(std::uint8_t node, const Rpdo1& pdo) {
  CanFrame f;
  f.id = cia301::kRpdo1Base + node;
  f.dlc = 6;
  put_u16(f.data, 0, pdo.controlword);
  put_u32(f.data, 2, static_cast<std::uint32_t>(pdo.target_velocity));
  return f;
}

std::optional<Rpdo1> decode_rpdo1(std::uint8_t node, const CanFrame& frame) {
  if (frame.id != cia301::kRpdo1Base + node || frame.dlc != 6) {
    return std::nullopt;
  }
  return Rpdo1{get_u16(frame.data, 0), static_cast<std::int32_t>(get_u32(frame.data, 2))};
}

CanFrame encode_tpdo1(std::uint8_t node, const Tpdo1& pdo) {
  CanFrame f;
  f.id = cia301::kTpdo1Base + node;
  f.dlc = 6;
  put_u16(f.data, 0, pdo.statusword);
  put_u32(f.data, 2, static_cast<std::uint32_t>(pdo.velocity_actual));
  return f;
}

std::optional<Tpdo1> decode_tpdo1(std::uint8_t node, const CanFrame& frame) {
  if (frame.id != cia301::kTpdo1Base + node || frame.dlc != 6) {
    return std::nullopt;
  }
  return Tpdo1{get_u16(frame.data, 0), static_cast<std::int32_t>(get_u32(frame.data, 2))};
}

CanFrame encode_tpdo2(std::uint8_t node, const Tpdo2& pdo) {
  CanFrame f;
  f.id = cia301::kTpdo2Base + node;
  f.dlc = 4;
  put_u32(f.data, 0, static_cast<std::uint32_t>(pdo.position_actual));
  return f;
}

std::optional<Tpdo2> decode_tpdo2(std::uint8_t node, const CanFrame& frame) {
  if (frame.id != cia301::kTpdo2Base + node || frame.dlc != 4) {
    return std::nullopt;
  }
  return Tpdo2{static_cast<std::int32_t>(get_u32(frame.data, 0))};
}

}  // namespace robogame::protocol::cia402
