#pragma once
// SCIP 2.0 encoding: commands (host to sensor) and replies (sensor to host, for the emulator and tests).
// Pure: everything is written into a caller's buffer; nothing allocates.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace robogame::protocol::scip {

// Longest tag SCIP accepts after ';' (characters of [A-Za-z0-9 ._+@]).
inline constexpr std::size_t kMaxTagLength = 16;

// True when `tag` is a valid SCIP tag (at most 16 characters of [A-Za-z0-9 ._+@]).
bool valid_tag(std::string_view tag);

// Writes `command` (e.g. "QT", "VV", "SCIP2.0"), then ";tag" when a tag is given, then LF into `out`.
// Returns the bytes written, 0 when the tag is invalid, the command contains LF or `out` is too small.
std::size_t encode_command(std::string_view command, std::string_view tag, std::span<char> out);

struct ScanCommand {
  bool continuous = true;     // MD/MS (true) or GD/GS (false)
  bool three_char = true;     // MD/GD (3-character ranges) or MS/GS (2-character)
  std::uint16_t first = 0;    // first step, 0..9999
  std::uint16_t last = 0;     // last step, first..9999
  std::uint8_t cluster = 1;   // 0..99
  std::uint8_t interval = 0;  // MD/MS: 0..9 scans skipped between two sent
  std::uint8_t scans = 0;     // MD/MS: number of scans, 0 = forever (0..99)
};

// Writes e.g. "MD0044072501000" + optional ";tag" + LF. Returns the bytes written, 0 when a field is out of
// range, the tag is invalid or `out` is too small.
std::size_t encode_scan_command(const ScanCommand& cmd, std::string_view tag, std::span<char> out);

// Builds one reply line by line, with the checksums. Every append returns false (and the writer stays
// failed, later appends do nothing) when `out` is too small or an argument is invalid.
class ReplyWriter {
 public:
  explicit ReplyWriter(std::span<char> out) : out_(out) {}

  // The echo line (no checksum).
  bool echo(std::string_view text);
  // A status line: two characters + checksum + LF (or, for SCIP 1.1 replies, one character + LF).
  bool status(std::string_view code);
  // A timestamp line: 4 characters (24-bit milliseconds, higher bits dropped) + checksum + LF.
  bool timestamp(std::uint32_t ms);
  // Data lines: every value in `chars` characters, joined and cut into lines of 64 + checksum + LF.
  bool data(std::span<const std::uint32_t> values, std::size_t chars);
  // An info line "key:value;S" (the ';' is not summed).
  bool info(std::string_view key, std::string_view value);
  // Any raw line + LF (no checksum), e.g. for fault injection.
  bool raw_line(std::string_view text);
  // The empty line that ends a reply.
  bool end();

  bool ok() const { return ok_; }
  std::size_t size() const { return size_; }
  std::span<char> written() const { return out_.first(size_); }
  // The writable bytes already written, e.g. to corrupt a checksum on purpose.
  char* data_begin() { return out_.data(); }

 private:
  bool put(char c);
  bool put(std::string_view s);

  std::span<char> out_;
  std::size_t size_ = 0;
  bool ok_ = true;
};

}  // namespace robogame::protocol::scip
