#pragma once
// The project's one way to turn a JSON value into text. Every writer (the control protocol's status, the
// simulator's summaries, scip-decode) goes through here, so all of them share the escaping policy:
//   - quote, backslash and every control character are escaped (\n, \t, \u001f, ...): the text is valid JSON;
//   - valid UTF-8 passes through unchanged;
//   - a byte sequence that is not valid UTF-8 is replaced by U+FFFD, never thrown out of the writer
//     (nlohmann's default would throw type_error 316 on the first such byte).

#include <nlohmann/json.hpp>

#include <string>

namespace robogame::json {

// Object keys keep the order in which they were set, so files and replies read in a fixed order.
using Object = nlohmann::ordered_json;

// `indent` < 0: one line; otherwise pretty-printed with that many spaces per level.
inline std::string json_text(const Object& value, int indent = -1) {
  return value.dump(indent, ' ', /*ensure_ascii=*/false, nlohmann::json::error_handler_t::replace);
}

}  // namespace robogame::json
