#pragma once
// SCIP 2.0 basics shared by the decoder and the encoder: the line checksum, the 6-bit character encoding,
// status classes and range error codes (Hokuyo URG-04LX; see docs/laser.md).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace robogame::protocol::scip {

// Longest line the decoder accepts (data lines are 64 payload chars + checksum; info lines are shorter).
inline constexpr std::size_t kMaxLineLength = 128;
// Payload characters per data line as the sensor cuts them.
inline constexpr std::size_t kDataLineChars = 64;
// Most range values one reply can carry (URG-04LX: 769 steps 0..768; UTM-30LX: 1081).
inline constexpr std::size_t kMaxSteps = 1088;
// Timestamps count milliseconds in 24 bits and wrap.
inline constexpr std::uint32_t kTimestampModulus = 1U << 24U;
// Ranges below this are error codes, not distances.
inline constexpr std::uint32_t kMinValidRangeMm = 20;

// ((sum of bytes) & 0x3F) + 0x30. Returns the checksum character of `bytes`.
constexpr char checksum(std::string_view bytes) {
  unsigned sum = 0;
  for (char c : bytes) {
    sum += static_cast<unsigned char>(c);
  }
  return static_cast<char>((sum & 0x3FU) + 0x30U);
}

// True when c is one of the 64 characters of the 6-bit encoding (0x30..0x6F).
constexpr bool is_encoded_char(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u >= 0x30U && u <= 0x6FU;
}

// Decodes `chars` (1 to 4 characters, most significant first). Returns the value, or -1 when a character
// lies outside 0x30..0x6F or the length is 0 or above 4.
constexpr std::int32_t decode_value(std::string_view chars) {
  if (chars.empty() || chars.size() > 4) {
    return -1;
  }
  std::int32_t value = 0;
  for (char c : chars) {
    if (!is_encoded_char(c)) {
      return -1;
    }
    value = (value << 6) | (static_cast<unsigned char>(c) - 0x30);
  }
  return value;
}

// Encodes `value` into `out.size()` characters (1 to 4). Returns false (out untouched) when the value does
// not fit in 6 * out.size() bits.
constexpr bool encode_value(std::uint32_t value, std::span<char> out) {
  if (out.empty() || out.size() > 4 || (value >> (6U * out.size())) != 0) {
    return false;
  }
  for (std::size_t i = out.size(); i-- > 0;) {
    out[i] = static_cast<char>((value & 0x3FU) + 0x30U);
    value >>= 6U;
  }
  return true;
}

// What a status line says.
enum class StatusClass : std::uint8_t {
  kOk,             // "00": command accepted / reply complete
  kScanData,       // "99": a scan of a running MD/MS follows
  kCommandError,   // "01".."20" and non-numeric codes: the command was refused (parameter error etc.)
  kStopped,        // "21".."49": processing stopped (e.g. by another command)
  kHardwareFault,  // "50".."97": hardware trouble (laser, motor): the sensor stops measuring
  kResumed,        // "98": operation resumed after a hardware fault
  kScip1Ok,        // "0" alone: SCIP 1.1 style success (e.g. the reply to "SCIP2.0" in SCIP 1.1 mode)
  kScip1Error,     // any other single character: SCIP 1.1 style refusal
};

// Classifies a status of one or two characters. Returns kCommandError for anything unrecognised.
StatusClass classify_status(std::string_view status);
// True for the success classes (00, 99 and SCIP 1.1's 0).
constexpr bool is_success(StatusClass c) {
  return c == StatusClass::kOk || c == StatusClass::kScanData || c == StatusClass::kScip1Ok;
}
// Returns a short stable name of the class ("ok", "scan_data", "command_error", ...).
std::string_view to_string(StatusClass c);

// Why a range value below 20 carries no distance (codes as listed in the URG-04LX manual).
enum class RangeError : std::uint8_t {
  kNone,            // a distance (>= 20 mm)
  kPossiblyFar,     // 0: object possibly beyond 22 m (no echo)
  kLowIntensity,    // 1..5: reflected light too weak
  kPossiblyAt5700,  // 6: object possibly at 5.7 m
  kNeighbourError,  // 7: the neighbouring steps have errors
  kRepeatedError,   // 9: the same step failed in the last two scans
  kPossiblyAt4096,  // 16: object possibly at 4096 mm
  kNotMeasurable,   // 19: distance not measurable
  kOther,           // 8, 10..15, 17, 18
};
// Returns the reason for a raw range value (kNone for values >= 20).
RangeError range_error(std::uint32_t raw_mm);
// Returns a short stable name of the reason ("low_intensity", ...).
std::string_view to_string(RangeError e);

// Extends 24-bit sensor timestamps to a monotonic 64-bit millisecond count. A step back of more than half
// the modulus is taken as a wrap; a smaller step back is kept (it is reported by the caller as a fault).
class TimestampUnwrapper {
 public:
  // Returns the unwrapped time in milliseconds of `raw` (only its low 24 bits are used).
  std::int64_t unwrap(std::uint32_t raw);
  void reset() { started_ = false; }

 private:
  bool started_ = false;
  std::uint32_t last_raw_ = 0;
  std::int64_t base_ = 0;
};

}  // namespace robogame::protocol::scip
