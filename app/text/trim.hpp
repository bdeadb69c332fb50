#pragma once
// Small text helpers for the line-oriented files and protocols of the app (face file, control protocol).

#include <string_view>

namespace robogame::text {

// `s` without leading and trailing spaces, tabs and carriage returns (a CRLF line's '\r' included).
inline std::string_view trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && blank(s.front())) {
    s.remove_prefix(1);
  }
  while (!s.empty() && blank(s.back())) {
    s.remove_suffix(1);
  }
  return s;
}

}  // namespace robogame::text
