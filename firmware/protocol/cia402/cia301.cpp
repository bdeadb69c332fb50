#include "firmware/protocol/cia402/cia301.hpp"

namespace robogame::protocol::cia301 {
namespace {

constexpr bool in_node_range(std::uint32_t id, std::uint32_t base) {
  return id > base && id <= base + 127;
}
constexpr std::uint8_t node_of(std::uint32_t id, std::uint32_t base) {
  return static_cast<std::uint8_t>(id - base);
}

constexpr std::uint8_t clamp_size(std::uint8_t size) {
  return size < 1 ? std::uint8_t{1} : (size > 4 ? std::uint8_t{4} : size);
}

// Bits 3..2 of an expedited command byte: n = number of bytes that do not hold data.
constexpr std::uint8_t unused_bytes_bits(std::uint8_t size) {
  return static_cast<std::uint8_t>((4 - clamp_size(size)) << 2);
}

// Only the low `size` bytes of an expedited value are data; the rest must not leak into the value.
constexpr std::uint32_t mask_to_size(std::uint32_t value, std::uint8_t size) {
  return size >= 4 || size == 0 ? value : value & ((std::uint32_t{1} << (8 * size)) - 1);
}

CanFrame sdo_frame(std::uint32_t id, std::uint8_t command, std::uint16_t index, std::uint8_t sub) {
  CanFrame f;
  f.id = id;
  f.dlc = 8;
  f.data[0] = command;
  put_u16(f.data, 1, index);
  f.data[3] = sub;
  return f;
}

}  // namespace

const char* sdo_abort_text(std::uint32_t code) {
  switch (code) {
    case 0x05030000:
      return "toggle bit not alternated";
    case abort_code::kTimeout:
      return "SDO protocol timed out";
    case abort_code::kCommandSpecifier:
      return "command specifier not valid or unknown";
    case abort_code::kUnsupportedAccess:
      return "unsupported access to an object";
    case abort_code::kWriteOnly:
      return "attempt to read a write-only object";
    case abort_code::kReadOnly:
      return "attempt to write a read-only object";
    case abort_code::kNoObject:
      return "object does not exist in the object dictionary";
    case abort_code::kCannotMap:
      return "object cannot be mapped to the PDO";
    case abort_code::kPdoTooLong:
      return "number and length of mapped objects exceed the PDO length";
    case abort_code::kLengthMismatch:
      return "data type does not match, length of service parameter does not match";
    case abort_code::kNoSubIndex:
      return "sub-index does not exist";
    case abort_code::kValueRange:
      return "invalid value for parameter";
    case abort_code::kGeneral:
      return "general error";
    case abort_code::kDeviceState:
      return "data cannot be transferred because of the present device state";
    default:
      return "unknown abort code";
  }
}

CanFrame encode_nmt(NmtCommand command, std::uint8_t node) {
  CanFrame f;
  f.id = kNmtId;
  f.dlc = 2;
  f.data[0] = static_cast<std::uint8_t>(command);
  f.data[1] = node;
  return f;
}

std::optional<NmtMessage> decode_nmt(const CanFrame& frame) {
  if (frame.id != kNmtId || frame.dlc != 2 || frame.data[1] > 127) {
    return std::nullopt;
  }
  switch (frame.data[0]) {
    case 0x01:
    case 0x02:
    case 0x80:
    case 0x81:
    case 0x82:
      return NmtMessage{static_cast<NmtCommand>(frame.data[0]), frame.data[1]};
    default:
      return std::nullopt;
  }
}

CanFrame encode_sync() {
  CanFrame f;
  f.id = kSyncId;
  f.dlc = 0;
  return f;
}

bool is_sync(const CanFrame& frame) {
  return frame.id == kSyncId && frame.dlc <= 1;
}

CanFrame encode_heartbeat(std::uint8_t node, NmtState state) {
  CanFrame f;
  f.id = kHeartbeatBase + node;
  f.dlc = 1;
  f.data[0] = static_cast<std::uint8_t>(state);
  return f;
}

std::optional<Heartbeat> decode_heartbeat(const CanFrame& frame) {
  if (!in_node_range(frame.id, kHeartbeatBase) || frame.dlc != 1) {
    return std::nullopt;
  }
  // Bit 7 is the toggle bit of node guarding replies; heartbeats keep it 0, so it is masked off here.
  const std::uint8_t state = frame.data[0] & 0x7F;
  switch (state) {
    case 0x00:
    case 0x04:
    case 0x05:
    case 0x7F:
      return Heartbeat{node_of(frame.id, kHeartbeatBase), static_cast<NmtState>(state)};
    default:
      return std::nullopt;
  }
}

CanFrame encode_emcy(const Emergency& emcy) {
  CanFrame f;
  f.id = kEmcyBase + emcy.node;
  f.dlc = 8;
  put_u16(f.data, 0, emcy.error_code);
  f.data[2] = emcy.error_register;
  for (std::size_t i = 0; i < emcy.vendor.size(); ++i) {
    f.data[3 + i] = emcy.vendor[i];
  }
  return f;
}

std::optional<Emergency> decode_emcy(const CanFrame& frame) {
  if (!in_node_range(frame.id, kEmcyBase) || frame.dlc != 8) {
    return std::nullopt;
  }
  Emergency e;
  e.node = node_of(frame.id, kEmcyBase);
  e.error_code = get_u16(frame.data, 0);
  e.error_register = frame.data[2];
  for (std::size_t i = 0; i < e.vendor.size(); ++i) {
    e.vendor[i] = frame.data[3 + i];
  }
  return e;
}

CanFrame encode_sdo_download(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                             std::uint8_t size) {
  // ccs = 1 (initiate download), e = 1 (expedited), s = 1 (size indicated).
  const auto command = static_cast<std::uint8_t>(0x23 | unused_bytes_bits(size));
  CanFrame f = sdo_frame(kSdoRequestBase + node, command, index, sub);
  put_u32(f.data, 4, mask_to_size(value, clamp_size(size)));
  return f;
}

CanFrame encode_sdo_upload_request(std::uint8_t node, std::uint16_t index, std::uint8_t sub) {
  return sdo_frame(kSdoRequestBase + node, 0x40, index, sub);
}

std::optional<SdoRequest> decode_sdo_request(const CanFrame& frame) {
  if (!in_node_range(frame.id, kSdoRequestBase) || frame.dlc != 8) {
    return std::nullopt;
  }
  SdoRequest r;
  r.node = node_of(frame.id, kSdoRequestBase);
  r.index = get_u16(frame.data, 1);
  r.sub = frame.data[3];
  const std::uint8_t command = frame.data[0];
  const std::uint8_t ccs = command >> 5;
  if (ccs == 2) {
    r.kind = SdoRequest::Kind::kUpload;
    return r;
  }
  if (ccs == 1 && (command & 0x02) != 0) {
    r.kind = SdoRequest::Kind::kDownload;
    r.size = (command & 0x01) != 0 ? static_cast<std::uint8_t>(4 - ((command >> 2) & 0x03)) : 0;
    r.value = mask_to_size(get_u32(frame.data, 4), r.size);
    return r;
  }
  return std::nullopt;
}

CanFrame encode_sdo_download_ack(std::uint8_t node, std::uint16_t index, std::uint8_t sub) {
  return sdo_frame(kSdoReplyBase + node, 0x60, index, sub);
}

CanFrame encode_sdo_upload_reply(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                                 std::uint32_t value, std::uint8_t size) {
  // scs = 2 (initiate upload), e = 1, s = 1.
  const auto command = static_cast<std::uint8_t>(0x43 | unused_bytes_bits(size));
  CanFrame f = sdo_frame(kSdoReplyBase + node, command, index, sub);
  put_u32(f.data, 4, mask_to_size(value, clamp_size(size)));
  return f;
}

CanFrame encode_sdo_abort(bool to_server, std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                          std::uint32_t code) {
  CanFrame f = sdo_frame((to_server ? kSdoRequestBase : kSdoReplyBase) + node, 0x80, index, sub);
  put_u32(f.data, 4, code);
  return f;
}

std::optional<SdoReply> decode_sdo_reply(const CanFrame& frame) {
  if (!in_node_range(frame.id, kSdoReplyBase) || frame.dlc != 8) {
    return std::nullopt;
  }
  SdoReply r;
  r.node = node_of(frame.id, kSdoReplyBase);
  r.index = get_u16(frame.data, 1);
  r.sub = frame.data[3];
  const std::uint8_t command = frame.data[0];
  if (command == 0x80) {
    r.kind = SdoReply::Kind::kAbort;
    r.abort_code = get_u32(frame.data, 4);
  } else if ((command >> 5) == 3) {
    r.kind = SdoReply::Kind::kDownloadAck;
  } else if ((command >> 5) == 2 && (command & 0x02) != 0) {
    r.kind = SdoReply::Kind::kUploadData;
    r.size = (command & 0x01) != 0 ? static_cast<std::uint8_t>(4 - ((command >> 2) & 0x03)) : 0;
    r.value = mask_to_size(get_u32(frame.data, 4), r.size);
  } else {
    r.kind = SdoReply::Kind::kUnsupported;
  }
  return r;
}

}  // namespace robogame::protocol::cia301
