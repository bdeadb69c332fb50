#pragma once
// Incremental SCIP 2.0 reply decoder. Bytes go in as they arrive, in any chunking; complete replies come out
// one at a time. Pure and allocation-free: every buffer has a fixed capacity (docs/laser.md has the state
// machine and the invariants).
//
// Use:
//   for (auto rest = bytes; !rest.empty();) {
//     auto r = decoder.feed(rest);
//     rest = rest.subspan(r.consumed);
//     if (r.reply_ready) use(decoder.reply());   // valid until the next feed()/finish()/reset()
//   }
//
// Policies: a bad status, timestamp or data line checksum rejects that reply only (it is still handed out,
// with `error` set, so that it can be counted); a bad info-line checksum is a warning on that entry. Lines
// longer than kMaxLineLength reject their reply. Bytes outside any reply (garbage) are counted and dropped;
// decoding resynchronises on the next reply.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "firmware/protocol/scip/scip.hpp"

namespace robogame::protocol::scip {

// What kind of command a reply answers, from its echo.
enum class CommandKind : std::uint8_t {
  kUnknown,  // an echo the decoder does not know: lines after the status are only counted
  kScan,     // MD, MS, GD, GS
  kInfo,     // VV, PP, II
  kTime,     // TM
  kControl,  // QT, RS, BM, SCIP2.0, SS, CR, HS, ...: status only
};

enum class ReplyError : std::uint8_t {
  kNone,
  kMissingStatus,         // the reply ended before a status line
  kMalformedStatus,       // a status line of the wrong length
  kBadStatusChecksum,     // strict
  kMalformedTimestamp,    // not 4 encoded characters + checksum
  kBadTimestampChecksum,  // strict
  kBadDataChecksum,       // strict: the scan is lost, nothing else
  kMalformedData,         // a character outside 0x30..0x6F, an empty data line or a partial value at the end
  kMissingData,           // status 99 (or GD/GS 00) without a timestamp
  kStepCountMismatch,     // fewer or more values than the echo asked for
  kTooManySteps,          // more than kMaxSteps values
  kLineTooLong,           // a line longer than kMaxLineLength
  kTruncated,             // the input ended (finish()) in the middle of the reply
};
inline constexpr std::size_t kReplyErrorCount = static_cast<std::size_t>(ReplyError::kTruncated) + 1;
// Returns a short stable name of the error ("bad_data_checksum", ...).
std::string_view to_string(ReplyError e);

// Parameters of a scan command as echoed (MDsssseeeeccinn / GDsssseeeecc).
struct ScanEcho {
  bool valid = false;          // the echo had the expected digits
  std::uint16_t first = 0;     // first step
  std::uint16_t last = 0;      // last step
  std::uint16_t cluster = 1;   // steps merged into one value (0 in the echo means 1)
  std::uint8_t interval = 0;   // MD/MS: scans skipped between two sent
  std::uint8_t remaining = 0;  // MD/MS: scans still to come (00 = forever)
  bool has_remaining = false;  // MD/MS only
};

inline constexpr std::size_t kMaxInfoEntries = 16;
inline constexpr std::size_t kMaxInfoKey = 8;
inline constexpr std::size_t kMaxInfoValue = 96;

struct InfoEntry {
  std::array<char, kMaxInfoKey> key_chars{};
  std::array<char, kMaxInfoValue> value_chars{};
  std::uint8_t key_len = 0;
  std::uint8_t value_len = 0;
  bool checksum_ok = false;  // false: a warning, the value is kept (some firmware sends a wrong SERI sum)
  bool truncated = false;    // key or value longer than its buffer: cut

  std::string_view key() const { return {key_chars.data(), key_len}; }
  std::string_view value() const { return {value_chars.data(), value_len}; }
};

struct Reply {
  CommandKind kind = CommandKind::kUnknown;
  std::array<char, kMaxLineLength> echo_chars{};
  std::uint8_t echo_len = 0;
  std::array<char, 2> status_chars{};
  std::uint8_t status_len = 0;  // 2 (SCIP 2.0) or 1 (SCIP 1.1); 0 when missing
  StatusClass status_class = StatusClass::kCommandError;
  bool has_timestamp = false;
  std::uint32_t timestamp = 0;  // milliseconds, 24 bits
  ScanEcho scan{};
  std::uint8_t encoding = 0;  // characters per range value: 3 (MD/GD), 2 (MS/GS), 0 otherwise
  std::uint16_t range_count = 0;
  // Raw values in millimetres; values below 20 are error codes (see range_error()).
  std::array<std::uint32_t, kMaxSteps> ranges_mm{};
  std::array<InfoEntry, kMaxInfoEntries> info{};
  std::uint8_t info_count = 0;
  std::uint8_t info_dropped = 0;   // entries beyond kMaxInfoEntries
  std::uint8_t info_warnings = 0;  // entries with a bad checksum or without ';'
  std::uint16_t extra_lines = 0;   // body lines of replies without a known body
  ReplyError error = ReplyError::kNone;
  std::uint16_t error_line = 0;  // line of the reply (0 = echo) where the error was seen

  std::string_view echo() const { return {echo_chars.data(), echo_len}; }
  std::string_view status() const { return {status_chars.data(), status_len}; }
  // The command's name: "SCIP2.0" or the echo's first two letters.
  std::string_view command() const { return echo().substr(0, echo().substr(0, 7) == "SCIP2.0" ? 7 : 2); }
  bool ok() const { return error == ReplyError::kNone; }
  // A complete, checksum-clean scan with a timestamp.
  bool is_scan() const { return ok() && kind == CommandKind::kScan && has_timestamp; }
  std::span<const std::uint32_t> ranges() const { return {ranges_mm.data(), range_count}; }
  // Returns the entry with this key, or nullptr.
  const InfoEntry* find_info(std::string_view key) const;
};

struct DecoderCounters {
  std::uint64_t bytes = 0;
  std::uint64_t replies = 0;   // replies handed out, good or not
  std::uint64_t scans = 0;     // good scans
  std::uint64_t rejected = 0;  // replies handed out with an error
  std::array<std::uint64_t, kReplyErrorCount> by_error{};
  std::uint64_t garbage_bytes = 0;      // bytes dropped outside replies
  std::uint64_t stray_empty_lines = 0;  // empty lines between replies
  std::uint64_t info_warnings = 0;
  std::uint64_t reanchored = 0;  // a garbage line was taken for an echo and the real echo followed
};

class Decoder {
 public:
  struct FeedResult {
    std::size_t consumed = 0;  // bytes of the input used; the rest belongs to the next call
    bool reply_ready = false;  // reply() holds a complete reply
  };

  // Consumes bytes up to and including the end of the first reply completed in them. Returns how many bytes
  // were used and whether a reply is ready; never fails (bad input becomes an error reply or garbage count).
  FeedResult feed(std::span<const char> bytes);
  FeedResult feed(std::span<const std::uint8_t> bytes) {
    return feed(std::span<const char>(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  }
  // Declares the end of the input. Returns true when a partial reply was pending: it is then in reply()
  // with error kTruncated. A partial line between replies is counted as garbage.
  bool finish();
  // Drops any partial line and reply (e.g. after the port was reopened); counters are kept.
  void reset();

  // The last completed reply. Valid until the next feed(), finish() or reset().
  const Reply& reply() const { return reply_; }
  const DecoderCounters& counters() const { return counters_; }
  // True between the echo of a reply and its end.
  bool in_reply() const { return state_ != State::kIdle; }

 private:
  enum class State : std::uint8_t { kIdle, kStatus, kBody, kSkip };

  bool on_line(const char* line, std::size_t len, bool overlong);
  bool on_idle_line(const char* line, std::size_t len);
  void on_status_line(const char* line, std::size_t len);
  void on_body_line(const char* line, std::size_t len);
  void on_data_line(const char* line, std::size_t len);
  void on_info_line(const char* line, std::size_t len);
  void begin_reply(const char* echo, std::size_t len);
  void fail(ReplyError e);
  bool end_reply();

  State state_ = State::kIdle;
  std::array<char, kMaxLineLength> line_{};
  std::size_t line_len_ = 0;
  bool line_overlong_ = false;
  std::uint16_t reply_line_ = 0;  // lines of the current reply so far
  std::array<char, 4> carry_{};   // characters of a value cut by a line break
  std::uint8_t carry_len_ = 0;
  Reply reply_{};
  DecoderCounters counters_{};
};

}  // namespace robogame::protocol::scip
