#pragma once
// CiA 402 (drives and motion control) in profile velocity mode: the object indices, the process data objects
// we map, and the power state machine as pure functions, for the master (statusword -> state, state ->
// controlword) and for an emulated drive (controlword -> transition).

#include <cstdint>
#include <optional>

#include "firmware/protocol/cia402/can_frame.hpp"

namespace robogame::protocol::cia402 {

// Object dictionary indices.
namespace object {
inline constexpr std::uint16_t kDeviceType = 0x1000;
inline constexpr std::uint16_t kErrorRegister = 0x1001;
inline constexpr std::uint16_t kConsumerHeartbeatTime = 0x1016;  // sub 1: (node << 16) | ms
inline constexpr std::uint16_t kProducerHeartbeatTime = 0x1017;  // u16 ms
inline constexpr std::uint16_t kRpdo1Communication = 0x1400;
inline constexpr std::uint16_t kRpdo1Mapping = 0x1600;
inline constexpr std::uint16_t kTpdo1Communication = 0x1800;
inline constexpr std::uint16_t kTpdo2Communication = 0x1801;
inline constexpr std::uint16_t kTpdo1Mapping = 0x1A00;
inline constexpr std::uint16_t kTpdo2Mapping = 0x1A01;
inline constexpr std::uint16_t kAbortConnectionOption = 0x6007;  // i16
inline constexpr std::uint16_t kControlword = 0x6040;            // u16
inline constexpr std::uint16_t kStatusword = 0x6041;             // u16
inline constexpr std::uint16_t kQuickStopOption = 0x605A;        // i16
inline constexpr std::uint16_t kModesOfOperation = 0x6060;       // i8
inline constexpr std::uint16_t kModesOfOperationDisplay = 0x6061;
inline constexpr std::uint16_t kPositionActual = 0x6064;         // i32, encoder counts
inline constexpr std::uint16_t kVelocityActual = 0x606C;         // i32, drive velocity units
inline constexpr std::uint16_t kProfileAcceleration = 0x6083;    // u32
inline constexpr std::uint16_t kProfileDeceleration = 0x6084;    // u32
inline constexpr std::uint16_t kQuickStopDeceleration = 0x6085;  // u32
inline constexpr std::uint16_t kTargetVelocity = 0x60FF;         // i32
}  // namespace object

inline constexpr std::int8_t kProfileVelocityMode = 3;

// PDO communication parameter sub 1 bit 31: the PDO does not exist (must be set while remapping).
inline constexpr std::uint32_t kPdoInvalid = 0x80000000U;
// Transmission type 1: a TPDO is sent after every SYNC. 0xFF: an RPDO acts as soon as it is received.
inline constexpr std::uint8_t kTransmissionEverySync = 1;
inline constexpr std::uint8_t kTransmissionEvent = 0xFF;

// Controlword values the master sends (CiA 402 table "device control commands").
namespace controlword {
inline constexpr std::uint16_t kDisableVoltage = 0x0000;
inline constexpr std::uint16_t kQuickStop = 0x0002;
inline constexpr std::uint16_t kShutdown = 0x0006;
inline constexpr std::uint16_t kSwitchOn = 0x0007;
inline constexpr std::uint16_t kEnableOperation = 0x000F;
inline constexpr std::uint16_t kFaultReset = 0x0080;
inline constexpr std::uint16_t kHalt = 0x0100;
}  // namespace controlword

enum class DriveState : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
  kUnknown,  // a statusword matching no row of the table
};

// Returns a stable lower-case name ("operation enabled"). Never fails.
const char* drive_state_name(DriveState state);

// Statusword -> state by the CiA 402 masks (0x4F / 0x6F). Returns kUnknown for a pattern in no row.
DriveState decode_statusword(std::uint16_t statusword);

// State -> statusword bits 0..6 (for emulated drives), plus bit 4 voltage enabled where the state has power.
// Returns the statusword; kUnknown gives 0.
std::uint16_t encode_statusword(DriveState state);

// Statusword bits beyond the state.
namespace statusword {
inline constexpr std::uint16_t kWarning = 1U << 7;
inline constexpr std::uint16_t kRemote = 1U << 9;
inline constexpr std::uint16_t kTargetReached = 1U << 10;
}  // namespace statusword

// The master's side: the controlword that moves a drive in `state` one step toward operation enabled.
// `previous` is the controlword sent on the previous cycle; it decides the fault reset edge (bit 7 must rise,
// so in the fault state the result alternates 0x80 / 0x00). Returns the controlword; never fails.
std::uint16_t controlword_toward_enabled(DriveState state, std::uint16_t previous);

// What an emulated drive reads from a controlword (CiA 402 "device control commands").
enum class Command : std::uint8_t {
  kNone,  // bit 7 held high without an edge: no command
  kShutdown,
  kSwitchOn,  // also "disable operation" in operation enabled
  kEnableOperation,
  kDisableVoltage,
  kQuickStop,
  kFaultReset,
};

// Returns the command encoded by `cw`; `previous` is the last controlword received (fault reset needs the
// rising edge of bit 7). Never fails.
Command decode_controlword(std::uint16_t cw, std::uint16_t previous);

// The device's side: the state after `command` in `state`, for the transitions a command triggers (CiA 402
// transitions 2..12, 15, 16). quick_stop_option is 0x605A: 5..8 allow quick stop active -> operation enabled.
// Automatic transitions (self-test, fault reaction, end of quick stop) are the device's own business.
// Returns the new state (unchanged when the command does not apply). Never fails.
DriveState device_transition(DriveState state, Command command, std::int16_t quick_stop_option);

// RPDO1: controlword + target velocity (0x200 + node, 6 bytes).
struct Rpdo1 {
  std::uint16_t controlword = 0;
  std::int32_t target_velocity = 0;
};
// TPDO1: statusword + velocity actual (0x180 + node, 6 bytes).
struct Tpdo1 {
  std::uint16_t statusword = 0;
  std::int32_t velocity_actual = 0;
};
// TPDO2: position actual (0x280 + node, 4 bytes). Position does not fit beside TPDO1's 6 bytes.
struct Tpdo2 {
  std::int32_t position_actual = 0;
};

// Each encoder returns the frame; each decoder returns the content or nullopt when the id is not that PDO
// of `node` or the length is not the mapped length.
CanFrame encode_rpdo1(std::uint8_t node, const Rpdo1& pdo);
std::optional<Rpdo1> decode_rpdo1(std::uint8_t node, const CanFrame& frame);
CanFrame encode_tpdo1(std::uint8_t node, const Tpdo1& pdo);
std::optional<Tpdo1> decode_tpdo1(std::uint8_t node, const CanFrame& frame);
CanFrame encode_tpdo2(std::uint8_t node, const Tpdo2& pdo);
std::optional<Tpdo2> decode_tpdo2(std::uint8_t node, const CanFrame& frame);

}  // namespace robogame::protocol::cia402
