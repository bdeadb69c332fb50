#include "firmware/protocol/scip/decoder.hpp"

#include <algorithm>
#include <cstring>

namespace robogame::protocol::scip {
namespace {

bool is_upper(char c) {
  return c >= 'A' && c <= 'Z';
}
bool is_printable(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u >= 0x20U && u <= 0x7EU;
}

// Parses `n` decimal digits at s. Returns -1 when one is not a digit.
int parse_digits(const char* s, std::size_t n) {
  int v = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (s[i] < '0' || s[i] > '9') {
      return -1;
    }
    v = v * 10 + (s[i] - '0');
  }
  return v;
}

ScanEcho parse_scan_echo(std::string_view echo, bool continuous) {
  ScanEcho e;
  const std::size_t need = continuous ? 15 : 12;
  if (echo.size() < need || (echo.size() > need && echo[need] != ';')) {
    return e;
  }
  const int first = parse_digits(echo.data() + 2, 4);
  const int last = parse_digits(echo.data() + 6, 4);
  const int cluster = parse_digits(echo.data() + 10, 2);
  if (first < 0 || last < 0 || cluster < 0 || last < first) {
    return e;
  }
  e.first = static_cast<std::uint16_t>(first);
  e.last = static_cast<std::uint16_t>(last);
  e.cluster = static_cast<std::uint16_t>(cluster == 0 ? 1 : cluster);
  if (continuous) {
    const int interval = parse_digits(echo.data() + 12, 1);
    const int remaining = parse_digits(echo.data() + 13, 2);
    if (interval < 0 || remaining < 0) {
      return e;
    }
    e.interval = static_cast<std::uint8_t>(interval);
    e.remaining = static_cast<std::uint8_t>(remaining);
    e.has_remaining = true;
  }
  e.valid = true;
  return e;
}

// Sums n bytes into `sum` and checks that every one is in 0x30..0x6F. Eight bytes at a time (SWAR): a
// byte b is valid when its top bit is clear and b + 0x10 has bits 7..6 equal to 01; with the top bit
// cleared first, adding 0x10 cannot carry into the next byte. Returns false when a byte is outside.
bool sum_encoded_chars(const char* p, std::size_t n, unsigned& sum) {
  constexpr std::uint64_t kLow = 0x00FF00FF00FF00FFULL;
  constexpr std::uint64_t kTop = 0x8080808080808080ULL;
  constexpr std::uint64_t kSeven = 0x7F7F7F7F7F7F7F7FULL;
  constexpr std::uint64_t kTen = 0x1010101010101010ULL;
  constexpr std::uint64_t kHigh2 = 0xC0C0C0C0C0C0C0C0ULL;
  constexpr std::uint64_t kForty = 0x4040404040404040ULL;
  std::uint64_t lanes = 0;  // four 16-bit partial sums; a line of 128 bytes adds at most 16 * 510
  std::uint64_t bad = 0;
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t x;
    std::memcpy(&x, p + i, 8);
    lanes += (x & kLow) + ((x >> 8U) & kLow);
    bad |= (x & kTop) | ((((x & kSeven) + kTen) & kHigh2) ^ kForty);
  }
  unsigned total = static_cast<unsigned>((lanes & 0xFFFFU) + ((lanes >> 16U) & 0xFFFFU) +
                                         ((lanes >> 32U) & 0xFFFFU) + (lanes >> 48U));
  unsigned tail_bad = 0;
  for (; i < n; ++i) {
    const auto u = static_cast<unsigned char>(p[i]);
    total += u;
    tail_bad |= static_cast<unsigned>(static_cast<unsigned char>(u - 0x30U) > 0x3FU);
  }
  sum = total;
  return bad == 0 && tail_bad == 0;
}

// True when `cmd` (two letters) names a command this decoder knows.
bool known_command(std::string_view cmd) {
  static constexpr std::string_view kCommands[] = {"MD", "MS", "GD", "GS", "VV", "PP", "II", "QT", "RS",
                                                   "BM", "TM", "SS", "CR", "HS", "RT", "DB", "SC"};
  for (std::string_view c : kCommands) {
    if (cmd == c) {
      return true;
    }
  }
  return false;
}

// True when `echo` starts with a command this decoder knows, in its echoed form.
bool known_echo(std::string_view echo) {
  if (echo.size() < 2) {
    return false;
  }
  const std::string_view cmd = echo.substr(0, 2);
  const bool tag_or_end2 = echo.size() == 2 || echo[2] == ';';
  if (cmd == "MD" || cmd == "MS") {
    return parse_scan_echo(echo, true).valid;
  }
  if (cmd == "GD" || cmd == "GS") {
    return parse_scan_echo(echo, false).valid;
  }
  if (echo.substr(0, 7) == "SCIP2.0") {
    return echo.size() == 7 || echo[7] == ';';
  }
  if (cmd == "VV" || cmd == "PP" || cmd == "II" || cmd == "QT" || cmd == "RS" || cmd == "BM" || cmd == "TM" ||
      cmd == "SS" || cmd == "CR" || cmd == "HS" || cmd == "RT") {
    return tag_or_end2 || cmd == "TM" || cmd == "SS" || cmd == "CR" || cmd == "HS";
  }
  return false;
}

// Where the echo starts in a line that may have printable garbage in front of it: the first position from
// which the rest is a known echo, or 0 when there is none (the line is then taken whole).
std::size_t echo_start(std::string_view line) {
  if (line.size() < 2 || known_command(line.substr(0, 2))) {
    return 0;  // a known command with odd parameters is still that command's echo
  }
  for (std::size_t i = 1; i + 2 <= line.size(); ++i) {
    if (is_upper(line[i]) && is_upper(line[i + 1]) && known_echo(line.substr(i))) {
      return i;
    }
  }
  return 0;
}

// Where the echo starts in `line`: after the last unprintable byte and any printable junk before a known
// echo. Returns npos when the line is no echo (empty, or not starting with a capital letter).
std::size_t echo_offset(const char* line, std::size_t len) {
  std::size_t start = len;
  while (start > 0 && is_printable(line[start - 1])) {
    --start;
  }
  if (start == len) {
    return std::string_view::npos;
  }
  start += echo_start(std::string_view(line + start, len - start));
  return is_upper(line[start]) ? start : std::string_view::npos;
}

}  // namespace

std::string_view to_string(ReplyError e) {
  switch (e) {
    case ReplyError::kNone:
      return "none";
    case ReplyError::kMissingStatus:
      return "missing_status";
    case ReplyError::kMalformedStatus:
      return "malformed_status";
    case ReplyError::kBadStatusChecksum:
      return "bad_status_checksum";
    case ReplyError::kMalformedTimestamp:
      return "malformed_timestamp";
    case ReplyError::kBadTimestampChecksum:
      return "bad_timestamp_checksum";
    case ReplyError::kBadDataChecksum:
      return "bad_data_checksum";
    case ReplyError::kMalformedData:
      return "malformed_data";
    case ReplyError::kMissingData:
      return "missing_data";
    case ReplyError::kStepCountMismatch:
      return "step_count_mismatch";
    case ReplyError::kTooManySteps:
      return "too_many_steps";
    case ReplyError::kLineTooLong:
      return "line_too_long";
    case ReplyError::kTruncated:
      return "truncated";
  }
  return "unknown";
}

const InfoEntry* Reply::find_info(std::string_view key) const {
  for (std::size_t i = 0; i < info_count; ++i) {
    if (info[i].key() == key) {
      return &info[i];
    }
  }
  return nullptr;
}

Decoder::FeedResult Decoder::feed(std::span<const char> bytes) {
  const char* const begin = bytes.data();
  const char* const end = begin + bytes.size();
  const char* p = begin;
  while (p < end) {
    const auto* lf = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    if (lf == nullptr) {
      // Partial line: keep what fits, remember that the rest did not.
      const auto n = static_cast<std::size_t>(end - p);
      const std::size_t room = kMaxLineLength - line_len_;
      const std::size_t take = std::min(n, room);
      std::memcpy(line_.data() + line_len_, p, take);
      line_len_ += take;
      line_overlong_ = line_overlong_ || n > room;
      p = end;
      break;
    }
    const auto n = static_cast<std::size_t>(lf - p);
    const char* line = p;
    std::size_t len = n;
    bool overlong = line_overlong_;
    if (line_len_ != 0 || line_overlong_) {
      const std::size_t room = kMaxLineLength - line_len_;
      const std::size_t take = std::min(n, room);
      std::memcpy(line_.data() + line_len_, p, take);
      line_len_ += take;
      overlong = overlong || n > room;
      line = line_.data();
      len = line_len_;
    } else if (n > kMaxLineLength) {
      overlong = true;
    }
    line_len_ = 0;
    line_overlong_ = false;
    p = lf + 1;
    if (len != 0 && line[len - 1] == '\r') {
      --len;  // tolerate CR LF line ends
    }
    if (on_line(line, len, overlong)) {
      counters_.bytes += static_cast<std::uint64_t>(p - begin);
      return {static_cast<std::size_t>(p - begin), true};
    }
  }
  counters_.bytes += bytes.size();
  return {bytes.size(), false};
}

bool Decoder::finish() {
  const bool had_line = line_len_ != 0 || line_overlong_;
  line_len_ = 0;
  line_overlong_ = false;
  if (state_ == State::kIdle) {
    if (had_line) {
      ++counters_.garbage_bytes;  // at least one byte; the exact count of an over-long tail is not kept
    }
    return false;
  }
  fail(ReplyError::kTruncated);
  return end_reply();
}

void Decoder::reset() {
  state_ = State::kIdle;
  line_len_ = 0;
  line_overlong_ = false;
  carry_len_ = 0;
  reply_line_ = 0;
}

bool Decoder::on_line(const char* line, std::size_t len, bool overlong) {
  if (state_ == State::kIdle) {
    if (overlong) {
      begin_reply(line, 0);
      fail(ReplyError::kLineTooLong);
      ++counters_.garbage_bytes;
      return false;
    }
    return on_idle_line(line, len);
  }
  ++reply_line_;
  if (len == 0 && !overlong) {
    if (state_ == State::kStatus) {
      fail(ReplyError::kMissingStatus);
    }
    return end_reply();
  }
  if (state_ == State::kSkip) {
    return false;
  }
  if (overlong) {
    fail(ReplyError::kLineTooLong);
    return false;
  }
  if (state_ == State::kStatus) {
    on_status_line(line, len);
  } else {
    on_body_line(line, len);
  }
  return false;
}

bool Decoder::on_idle_line(const char* line, std::size_t len) {
  if (len == 0) {
    ++counters_.stray_empty_lines;
    return false;
  }
  // Garbage glued in front of an echo is counted and dropped; a line that is no echo is all garbage.
  const std::size_t start = echo_offset(line, len);
  if (start == std::string_view::npos) {
    counters_.garbage_bytes += len;
    return false;
  }
  counters_.garbage_bytes += start;
  begin_reply(line + start, len - start);
  return false;
}

void Decoder::begin_reply(const char* echo, std::size_t len) {
  Reply& r = reply_;
  r.kind = CommandKind::kUnknown;
  r.echo_len = static_cast<std::uint8_t>(std::min(len, kMaxLineLength));
  std::memcpy(r.echo_chars.data(), echo, r.echo_len);
  r.status_len = 0;
  r.status_class = StatusClass::kCommandError;
  r.has_timestamp = false;
  r.timestamp = 0;
  r.scan = ScanEcho{};
  r.encoding = 0;
  r.range_count = 0;
  r.info_count = 0;
  r.info_dropped = 0;
  r.info_warnings = 0;
  r.extra_lines = 0;
  r.error = ReplyError::kNone;
  r.error_line = 0;
  carry_len_ = 0;
  reply_line_ = 0;
  state_ = State::kStatus;

  const std::string_view e = r.echo();
  if (e.size() >= 2) {
    const std::string_view cmd = e.substr(0, 2);
    if (cmd == "MD" || cmd == "MS" || cmd == "GD" || cmd == "GS") {
      r.kind = CommandKind::kScan;
      r.encoding = cmd[1] == 'D' ? 3 : 2;
      r.scan = parse_scan_echo(e, cmd[0] == 'M');
    } else if (cmd == "VV" || cmd == "PP" || cmd == "II") {
      r.kind = CommandKind::kInfo;
    } else if (cmd == "TM") {
      r.kind = CommandKind::kTime;
    } else if (cmd == "QT" || cmd == "RS" || cmd == "BM" || cmd == "SC" || cmd == "SS" || cmd == "CR" ||
               cmd == "HS" || cmd == "RT" || cmd == "DB") {
      r.kind = CommandKind::kControl;
    }
  }
}

void Decoder::fail(ReplyError e) {
  if (reply_.error == ReplyError::kNone) {
    reply_.error = e;
    reply_.error_line = reply_line_;
  }
  state_ = State::kSkip;
}

void Decoder::on_status_line(const char* line, std::size_t len) {
  // A status always starts with a digit; a line starting with two capitals is an echo, so the line taken
  // for an echo was garbage: start over on this one.
  const std::size_t start = echo_offset(line, len);
  if (start != std::string_view::npos && len - start >= 2 && is_upper(line[start + 1])) {
    counters_.garbage_bytes += reply_.echo_len + 1U + start;
    ++counters_.reanchored;
    begin_reply(line + start, len - start);
    return;
  }
  Reply& r = reply_;
  if (len == 3) {
    r.status_chars = {line[0], line[1]};
    r.status_len = 2;
    r.status_class = classify_status(r.status());
    if (checksum(std::string_view(line, 2)) != line[2]) {
      fail(ReplyError::kBadStatusChecksum);
      return;
    }
  } else if (len == 1) {
    r.status_chars = {line[0], '\0'};
    r.status_len = 1;
    r.status_class = classify_status(r.status());
  } else {
    fail(ReplyError::kMalformedStatus);
    return;
  }
  state_ = State::kBody;
}

void Decoder::on_body_line(const char* line, std::size_t len) {
  Reply& r = reply_;
  switch (r.kind) {
    case CommandKind::kScan:
      if (!r.has_timestamp) {
        if (len != 5) {
          fail(ReplyError::kMalformedTimestamp);
          return;
        }
        if (checksum(std::string_view(line, 4)) != line[4]) {
          fail(ReplyError::kBadTimestampChecksum);
          return;
        }
        const std::int32_t ts = decode_value(std::string_view(line, 4));
        if (ts < 0) {
          fail(ReplyError::kMalformedTimestamp);
          return;
        }
        r.timestamp = static_cast<std::uint32_t>(ts);
        r.has_timestamp = true;
        return;
      }
      on_data_line(line, len);
      return;
    case CommandKind::kInfo:
      on_info_line(line, len);
      return;
    case CommandKind::kTime:
      if (!r.has_timestamp && len == 5 && checksum(std::string_view(line, 4)) == line[4]) {
        const std::int32_t ts = decode_value(std::string_view(line, 4));
        if (ts >= 0) {
          r.timestamp = static_cast<std::uint32_t>(ts);
          r.has_timestamp = true;
          return;
        }
      }
      ++r.extra_lines;
      return;
    case CommandKind::kControl:
    case CommandKind::kUnknown:
      ++r.extra_lines;
      return;
  }
}

void Decoder::on_data_line(const char* line, std::size_t len) {
  Reply& r = reply_;
  if (len < 2) {
    fail(ReplyError::kMalformedData);
    return;
  }
  const std::size_t n = len - 1;
  unsigned sum = 0;
  if (!sum_encoded_chars(line, n, sum)) {
    // Checksum first: a corrupted line is reported as such even when the damage left a bad character.
    fail(static_cast<char>((sum & 0x3FU) + 0x30U) != line[n] ? ReplyError::kBadDataChecksum
                                                             : ReplyError::kMalformedData);
    return;
  }
  if (static_cast<char>((sum & 0x3FU) + 0x30U) != line[n]) {
    fail(ReplyError::kBadDataChecksum);
    return;
  }
  const std::size_t enc = r.encoding;
  std::size_t i = 0;
  std::size_t count = r.range_count;
  if (carry_len_ != 0) {
    while (carry_len_ < enc && i < n) {
      carry_[carry_len_++] = line[i++];
    }
    if (carry_len_ < enc) {
      return;  // a value spread over more than two lines (very short lines): keep collecting
    }
    if (count >= kMaxSteps) {
      fail(ReplyError::kTooManySteps);
      return;
    }
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < enc; ++k) {
      v = (v << 6U) | (static_cast<unsigned char>(carry_[k]) - 0x30U);
    }
    r.ranges_mm[count++] = v;
    carry_len_ = 0;
  }
  const std::size_t whole = (n - i) / enc;
  if (count + whole > kMaxSteps) {
    r.range_count = static_cast<std::uint16_t>(count);
    fail(ReplyError::kTooManySteps);
    return;
  }
  const auto* s = reinterpret_cast<const unsigned char*>(line + i);
  std::uint32_t* out = r.ranges_mm.data() + count;
  // Every character is in 0x30..0x6F (checked above), so the three offsets can be taken off at once.
  if (enc == 3) {
    constexpr std::uint32_t kBias = (0x30U << 12U) + (0x30U << 6U) + 0x30U;
    for (std::size_t k = 0; k < whole; ++k, s += 3) {
      out[k] =
          (static_cast<std::uint32_t>(s[0]) << 12U) + (static_cast<std::uint32_t>(s[1]) << 6U) + s[2] - kBias;
    }
  } else {
    constexpr std::uint32_t kBias = (0x30U << 6U) + 0x30U;
    for (std::size_t k = 0; k < whole; ++k, s += 2) {
      out[k] = (static_cast<std::uint32_t>(s[0]) << 6U) + s[1] - kBias;
    }
  }
  count += whole;
  i += whole * enc;
  while (i < n) {
    carry_[carry_len_++] = line[i++];
  }
  r.range_count = static_cast<std::uint16_t>(count);
}

void Decoder::on_info_line(const char* line, std::size_t len) {
  Reply& r = reply_;
  if (r.info_count >= kMaxInfoEntries) {
    ++r.info_dropped;
    return;
  }
  InfoEntry& e = r.info[r.info_count++];
  e = InfoEntry{};
  std::size_t content = len;
  if (len >= 2 && line[len - 2] == ';') {
    content = len - 2;
    e.checksum_ok = checksum(std::string_view(line, content)) == line[len - 1];
  }
  const std::string_view text(line, content);
  std::size_t colon = text.find(':');
  std::string_view key;
  std::string_view value = text;
  if (colon != std::string_view::npos) {
    key = text.substr(0, colon);
    value = text.substr(colon + 1);
  }
  const std::size_t key_len = std::min(key.size(), kMaxInfoKey);
  const std::size_t value_len = std::min(value.size(), kMaxInfoValue);
  std::memcpy(e.key_chars.data(), key.data(), key_len);
  std::memcpy(e.value_chars.data(), value.data(), value_len);
  e.key_len = static_cast<std::uint8_t>(key_len);
  e.value_len = static_cast<std::uint8_t>(value_len);
  e.truncated = key_len < key.size() || value_len < value.size();
  if (!e.checksum_ok) {
    ++r.info_warnings;
    ++counters_.info_warnings;
  }
}

bool Decoder::end_reply() {
  Reply& r = reply_;
  if (r.error == ReplyError::kNone && r.kind == CommandKind::kScan && is_success(r.status_class)) {
    const bool data_expected = r.status_class == StatusClass::kScanData || r.command()[0] == 'G';
    if (r.has_timestamp) {
      if (carry_len_ != 0) {
        fail(ReplyError::kMalformedData);
      } else if (r.scan.valid) {
        const std::size_t steps = static_cast<std::size_t>(r.scan.last - r.scan.first) + 1U;
        const std::size_t ceil_count = (steps + r.scan.cluster - 1U) / r.scan.cluster;
        const std::size_t floor_count = steps / r.scan.cluster;
        if (r.range_count != ceil_count && r.range_count != floor_count) {
          fail(ReplyError::kStepCountMismatch);
        }
      }
    } else if (data_expected) {
      fail(ReplyError::kMissingData);
    }
  }
  state_ = State::kIdle;
  carry_len_ = 0;
  ++counters_.replies;
  if (r.error != ReplyError::kNone) {
    ++counters_.rejected;
    ++counters_.by_error[static_cast<std::size_t>(r.error)];
  } else if (r.is_scan()) {
    ++counters_.scans;
  }
  return true;
}

}  // namespace robogame::protocol::scip
