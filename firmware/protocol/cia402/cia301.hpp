#pragma once
// CANopen application layer (CiA 301) frames a CiA 402 master needs: NMT, SYNC, heartbeat, EMCY and SDO
// expedited transfers. Pure byte codecs: encode_* build a frame, decode_* check the COB-ID, the length and
// the command byte and return std::nullopt for anything that is not that message. All multi-byte fields are
// little-endian, as CiA 301 prescribes.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "firmware/protocol/cia402/can_frame.hpp"

namespace robogame::protocol::cia301 {

// Function codes of the predefined connection set (COB-ID = base + node id).
inline constexpr std::uint32_t kNmtId = 0x000;
inline constexpr std::uint32_t kSyncId = 0x080;
inline constexpr std::uint32_t kEmcyBase = 0x080;
inline constexpr std::uint32_t kTpdo1Base = 0x180;
inline constexpr std::uint32_t kRpdo1Base = 0x200;
inline constexpr std::uint32_t kTpdo2Base = 0x280;
inline constexpr std::uint32_t kSdoReplyBase = 0x580;    // server (drive) -> client (master)
inline constexpr std::uint32_t kSdoRequestBase = 0x600;  // client (master) -> server (drive)
inline constexpr std::uint32_t kHeartbeatBase = 0x700;

// Returns true for a node id a device may have (1..127).
constexpr bool valid_node_id(unsigned node) {
  return node >= 1 && node <= 127;
}

enum class NmtCommand : std::uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};

// The state byte a node publishes in its heartbeat (0x00 is the one-off boot-up message).
enum class NmtState : std::uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};

struct NmtMessage {
  NmtCommand command;
  std::uint8_t node;  // 0 = every node
};

struct Heartbeat {
  std::uint8_t node;
  NmtState state;
};

struct Emergency {
  std::uint8_t node = 0;
  std::uint16_t error_code = 0;  // 0x0000 = "error reset or no error"
  std::uint8_t error_register = 0;
  std::array<std::uint8_t, 5> vendor{};
};

// SDO abort codes (CiA 301 table 22) the master and the emulated drives use.
namespace abort_code {
inline constexpr std::uint32_t kTimeout = 0x05040000;
inline constexpr std::uint32_t kCommandSpecifier = 0x05040001;
inline constexpr std::uint32_t kUnsupportedAccess = 0x06010000;
inline constexpr std::uint32_t kWriteOnly = 0x06010001;
inline constexpr std::uint32_t kReadOnly = 0x06010002;
inline constexpr std::uint32_t kNoObject = 0x06020000;
inline constexpr std::uint32_t kCannotMap = 0x06040041;
inline constexpr std::uint32_t kPdoTooLong = 0x06040042;
inline constexpr std::uint32_t kLengthMismatch = 0x06070010;
inline constexpr std::uint32_t kNoSubIndex = 0x06090011;
inline constexpr std::uint32_t kValueRange = 0x06090030;
inline constexpr std::uint32_t kGeneral = 0x08000000;
inline constexpr std::uint32_t kDeviceState = 0x08000022;
}  // namespace abort_code

// Returns a short English text for an abort code, or "unknown abort code". Never fails.
const char* sdo_abort_text(std::uint32_t code);

// What a master sends to a drive (0x600 + node).
struct SdoRequest {
  enum class Kind : std::uint8_t { kDownload, kUpload };
  Kind kind = Kind::kUpload;
  std::uint8_t node = 0;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint8_t size = 0;  // download: 1..4 bytes, or 0 when the request did not say (then 4 data bytes)
  std::uint32_t value = 0;
};

// What a drive answers (0x580 + node).
struct SdoReply {
  enum class Kind : std::uint8_t {
    kDownloadAck,  // scs 3: the value was written
    kUploadData,   // scs 2, expedited: value and size hold the data
    kAbort,        // cs 0x80: abort_code says why
    kUnsupported,  // a valid SDO reply we do not handle (segmented or block transfer)
  };
  Kind kind = Kind::kAbort;
  std::uint8_t node = 0;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint8_t size = 0;  // kUploadData: 1..4, or 0 when the drive did not say (then 4 bytes)
  std::uint32_t value = 0;
  std::uint32_t abort_code = 0;
};

// NMT command to `node` (0 = all). Returns the frame (COB-ID 0x000, 2 bytes).
CanFrame encode_nmt(NmtCommand command, std::uint8_t node);
// Returns the command, or nullopt if the frame is not a 2-byte NMT frame with a known command.
std::optional<NmtMessage> decode_nmt(const CanFrame& frame);

// SYNC without counter. Returns the frame (COB-ID 0x080, 0 bytes).
CanFrame encode_sync();
// Returns true for a SYNC frame (with or without the 1-byte counter).
bool is_sync(const CanFrame& frame);

// Heartbeat (or boot-up when state is kBootUp). Returns the frame (0x700 + node, 1 byte).
CanFrame encode_heartbeat(std::uint8_t node, NmtState state);
// Returns the heartbeat, or nullopt if not 0x701..0x77F with 1 byte and a known state byte.
std::optional<Heartbeat> decode_heartbeat(const CanFrame& frame);

// Returns the EMCY frame (0x080 + node, 8 bytes).
CanFrame encode_emcy(const Emergency& emcy);
// Returns the EMCY, or nullopt if not 0x081..0x0FF with 8 bytes.
std::optional<Emergency> decode_emcy(const CanFrame& frame);

// Expedited download request writing `size` (1..4) bytes of value. Returns the frame (0x600 + node, 8
// bytes); a size outside 1..4 is clamped into it.
CanFrame encode_sdo_download(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                             std::uint8_t size);
// Upload request. Returns the frame (0x600 + node, 8 bytes).
CanFrame encode_sdo_upload_request(std::uint8_t node, std::uint16_t index, std::uint8_t sub);
// Returns the request, or nullopt if not 0x601..0x67F with 8 bytes and an expedited download or an upload
// initiate (segmented downloads are reported as nullopt; the caller answers them with an abort).
std::optional<SdoRequest> decode_sdo_request(const CanFrame& frame);

// Server replies (used by the emulated drives). Each returns the frame (0x580 + node, 8 bytes).
CanFrame encode_sdo_download_ack(std::uint8_t node, std::uint16_t index, std::uint8_t sub);
CanFrame encode_sdo_upload_reply(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                                 std::uint32_t value, std::uint8_t size);
// Abort in either direction: to_server = true is a master's abort (0x600 + node), else a drive's (0x580).
CanFrame encode_sdo_abort(bool to_server, std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                          std::uint32_t code);
// Returns the reply, or nullopt if not 0x581..0x5FF with 8 bytes.
std::optional<SdoReply> decode_sdo_reply(const CanFrame& frame);

// PDO mapping entry: object index, sub-index and length in bits, as written to 0x16xx/0x1Axx.
constexpr std::uint32_t mapping_entry(std::uint16_t index, std::uint8_t sub, std::uint8_t bits) {
  return (std::uint32_t{index} << 16) | (std::uint32_t{sub} << 8) | bits;
}

// Little-endian helpers shared by the codecs.
constexpr std::uint16_t get_u16(const std::array<std::uint8_t, 8>& d, std::size_t at) {
  return static_cast<std::uint16_t>(d[at] | (d[at + 1] << 8));
}
constexpr std::uint32_t get_u32(const std::array<std::uint8_t, 8>& d, std::size_t at) {
  return std::uint32_t{d[at]} | (std::uint32_t{d[at + 1]} << 8) | (std::uint32_t{d[at + 2]} << 16) |
         (std::uint32_t{d[at + 3]} << 24);
}
constexpr void put_u16(std::array<std::uint8_t, 8>& d, std::size_t at, std::uint16_t v) {
  d[at] = static_cast<std::uint8_t>(v & 0xFF);
  d[at + 1] = static_cast<std::uint8_t>(v >> 8);
}
constexpr void put_u32(std::array<std::uint8_t, 8>& d, std::size_t at, std::uint32_t v) {
  for (std::size_t i = 0; i < 4; ++i) {
    d[at + i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFF);
  }
}

}  // namespace robogame::protocol::cia301
