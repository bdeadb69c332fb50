#include "firmware/protocol/scip/encoder.hpp"

#include <array>
#include <cstring>

#include "firmware/protocol/scip/scip.hpp"

namespace robogame::protocol::scip {
namespace {

bool tag_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == ' ' || c == '.' ||
         c == '_' || c == '+' || c == '@';
}

// Writes `value` as `n` decimal digits. Returns false when it does not fit.
bool put_digits(unsigned value, std::size_t n, char* out) {
  for (std::size_t i = n; i-- > 0;) {
    out[i] = static_cast<char>('0' + value % 10U);
    value /= 10U;
  }
  return value == 0;
}

}  // namespace

bool valid_tag(std::string_view tag) {
  if (tag.size() > kMaxTagLength) {
    return false;
  }
  for (char c : tag) {
    if (!tag_char(c)) {
      return false;
    }
  }
  return true;
}

std::size_t encode_command(std::string_view command, std::string_view tag, std::span<char> out) {
  if (command.empty() || command.find('\n') != std::string_view::npos || !valid_tag(tag)) {
    return 0;
  }
  const std::size_t need = command.size() + (tag.empty() ? 0 : tag.size() + 1) + 1;
  if (need > out.size()) {
    return 0;
  }
  char* p = out.data();
  std::memcpy(p, command.data(), command.size());
  p += command.size();
  if (!tag.empty()) {
    *p++ = ';';
    std::memcpy(p, tag.data(), tag.size());
    p += tag.size();
  }
  *p = '\n';
  return need;
}

std::size_t encode_scan_command(const ScanCommand& cmd, std::string_view tag, std::span<char> out) {
  std::array<char, 16> text{};
  text[0] = cmd.continuous ? 'M' : 'G';
  text[1] = cmd.three_char ? 'D' : 'S';
  bool fits = cmd.first <= cmd.last && put_digits(cmd.first, 4, &text[2]) &&
              put_digits(cmd.last, 4, &text[6]) && put_digits(cmd.cluster, 2, &text[10]);
  std::size_t len = 12;
  if (cmd.continuous) {
    fits = fits && put_digits(cmd.interval, 1, &text[12]) && put_digits(cmd.scans, 2, &text[13]);
    len = 15;
  }
  if (!fits) {
    return 0;
  }
  return encode_command(std::string_view(text.data(), len), tag, out);
}

bool ReplyWriter::put(char c) {
  if (!ok_ || size_ >= out_.size()) {
    ok_ = false;
    return false;
  }
  out_[size_++] = c;
  return true;
}

bool ReplyWriter::put(std::string_view s) {
  if (!ok_ || s.size() > out_.size() - size_) {
    ok_ = false;
    return false;
  }
  std::memcpy(out_.data() + size_, s.data(), s.size());
  size_ += s.size();
  return true;
}

bool ReplyWriter::echo(std::string_view text) {
  return raw_line(text);
}

bool ReplyWriter::raw_line(std::string_view text) {
  if (text.find('\n') != std::string_view::npos) {
    ok_ = false;
    return false;
  }
  return put(text) && put('\n');
}

bool ReplyWriter::status(std::string_view code) {
  if (code.size() == 1) {
    return put(code) && put('\n');
  }
  if (code.size() != 2) {
    ok_ = false;
    return false;
  }
  return put(code) && put(checksum(code)) && put('\n');
}

bool ReplyWriter::timestamp(std::uint32_t ms) {
  std::array<char, 4> chars{};
  encode_value(ms & (kTimestampModulus - 1U), chars);
  const std::string_view s(chars.data(), chars.size());
  return put(s) && put(checksum(s)) && put('\n');
}

bool ReplyWriter::data(std::span<const std::uint32_t> values, std::size_t chars) {
  if (chars < 1 || chars > 4) {
    ok_ = false;
    return false;
  }
  std::array<char, kDataLineChars> line{};
  std::size_t used = 0;
  unsigned sum = 0;
  std::array<char, 4> enc{};
  for (std::uint32_t v : values) {
    if (!encode_value(v, std::span<char>(enc.data(), chars))) {
      ok_ = false;
      return false;
    }
    for (std::size_t k = 0; k < chars; ++k) {
      line[used++] = enc[k];
      sum += static_cast<unsigned char>(enc[k]);
      if (used == kDataLineChars) {
        if (!put(std::string_view(line.data(), used)) || !put(static_cast<char>((sum & 0x3FU) + 0x30U)) ||
            !put('\n')) {
          return false;
        }
        used = 0;
        sum = 0;
      }
    }
  }
  if (used != 0) {
    return put(std::string_view(line.data(), used)) && put(static_cast<char>((sum & 0x3FU) + 0x30U)) &&
           put('\n');
  }
  return ok_;
}

bool ReplyWriter::info(std::string_view key, std::string_view value) {
  const unsigned sum = static_cast<unsigned char>(checksum(key)) - 0x30U + static_cast<unsigned char>(':') +
                       static_cast<unsigned char>(checksum(value)) - 0x30U;
  // checksum() masks, so add the parts' low 6 bits and mask again: (a + b + c) & 63 == ((a&63)+(b&63)+c)
  // & 63.
  return put(key) && put(':') && put(value) && put(';') && put(static_cast<char>((sum & 0x3FU) + 0x30U)) &&
         put('\n');
}

bool ReplyWriter::end() {
  return put('\n');
}

}  // namespace robogame::protocol::scip
