#include "app/face/face_file.hpp"

#include "app/files/regular_file.hpp"
#include "app/text/trim.hpp"

#include <charconv>

namespace robogame::face_file {
namespace {

using face::FaceTable;

constexpr std::uint32_t kFormatVersion = 1;

using text::trim;

std::vector<std::string_view> words(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) {
      ++i;
    }
    const std::size_t start = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') {
      ++i;
    }
    if (i > start) {
      out.push_back(s.substr(start, i - start));
    }
  }
  return out;
}

bool parse_int(std::string_view s, long min, long max, long& out) {
  long v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || v < min || v > max) {
    return false;
  }
  out = v;
  return true;
}

bool valid_name(std::string_view s) {
  if (s.empty() || s.size() > face::kMaxNameLength) {
    return false;
  }
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) {
      return false;
    }
  }
  return true;
}

class Parser {
 public:
  explicit Parser(FaceTable& table) : table_(table) {}

  void line(std::uint32_t number, std::string_view raw) {
    const std::string_view text = trim(raw);
    if (rows_wanted_ > 0) {
      row(number, text);
      return;
    }
    if (text.empty() || text.front() == '#') {
      return;
    }
    const std::vector<std::string_view> w = words(text);
    if (!version_seen_) {
      long v = 0;
      if (w.size() != 2 || w[0] != "robogame-face" || !parse_int(w[1], 0, 1000000, v)) {
        error(number, "the file must start with the format line 'robogame-face " +
                          std::to_string(kFormatVersion) + "'");
        version_seen_ = true;  // report it once, then read on
        return;
      }
      if (v != static_cast<long>(kFormatVersion)) {
        error(number, "format version " + std::to_string(v) + " is not known (this program reads version " +
                          std::to_string(kFormatVersion) + ")");
      }
      table_.version = static_cast<std::uint32_t>(v);
      version_seen_ = true;
      return;
    }
    if (w[0] == "event_hold_ms") {
      setting(number, w, 100, 60000, table_.event_hold_ms);
    } else if (w[0] == "fault_delay_ms") {
      setting(number, w, 0, 60000, table_.fault_delay_ms);
    } else if (w[0] == "close_distance_mm") {
      setting(number, w, 100, 10000, table_.close_distance_mm);
    } else if (w[0] == "distance_hysteresis_mm") {
      setting(number, w, 0, 1000, table_.distance_hysteresis_mm);
    } else if (w[0] == "expression") {
      expression(number, w);
    } else if (w[0] == "frame") {
      frame(number, w);
    } else if (w[0] == "map") {
      map(number, w);
    } else {
      error(number,
            "unknown line '" + std::string(w[0]) +
                "' (expected expression, frame, map or a setting; a frame's rows follow its frame line)");
    }
  }

  void finish(std::uint32_t last_line) {
    if (rows_wanted_ > 0) {
      frame_size_error(frame_line_, face::kHeight - rows_wanted_);
    }
    if (!version_seen_) {
      error(0,
            "the file is empty (it must start with 'robogame-face " + std::to_string(kFormatVersion) + "')");
    }
    for (std::uint8_t i = 0; i < table_.expression_count; ++i) {
      if (table_.expressions[i].frame_count == 0 && !frame_tried_[i]) {
        error(expression_lines_[i],
              "expression '" + std::string(table_.expressions[i].name_view()) + "' has no frame");
      }
    }
    for (std::size_t s = 0; s < face::kSituationCount; ++s) {
      if (table_.expression_of[s] == face::kNoExpression && !map_failed_[s]) {
        error(last_line, std::string("situation '") + face::to_string(static_cast<face::Situation>(s)) +
                             "' has no map line");
      }
    }
  }

  std::vector<FaceFileError> errors;

 private:
  void error(std::uint32_t line, std::string message) { errors.push_back({line, std::move(message)}); }

  void setting(std::uint32_t number, const std::vector<std::string_view>& w, long min, long max,
               std::uint16_t& out) {
    long v = 0;
    if (w.size() != 2 || !parse_int(w[1], min, max, v)) {
      error(number, std::string(w[0]) + " needs one whole number from " + std::to_string(min) + " to " +
                        std::to_string(max));
      return;
    }
    out = static_cast<std::uint16_t>(v);
  }

  void expression(std::uint32_t number, const std::vector<std::string_view>& w) {
    current_ = -1;
    expression_refused_ = true;  // until it is taken below: its frames then raise no errors of their own
    if (w.size() != 3 || (w[2] != "loop" && w[2] != "once")) {
      error(number, "expected 'expression NAME loop' or 'expression NAME once'");
      return;
    }
    if (!valid_name(w[1])) {
      error(number, "expression name '" + std::string(w[1]) + "': letters, digits and '_', at most " +
                        std::to_string(face::kMaxNameLength) + " characters");
      return;
    }
    if (table_.find(w[1]) != face::kNoExpression) {
      error(number, "expression '" + std::string(w[1]) + "' is defined twice");
      return;
    }
    if (table_.expression_count >= face::kMaxExpressions) {
      error(number, "more than " + std::to_string(face::kMaxExpressions) + " expressions");
      return;
    }
    face::FaceExpression& x = table_.expressions[table_.expression_count];
    w[1].copy(x.name.data(), w[1].size());
    x.name[w[1].size()] = '\0';
    x.loop = w[2] == "loop";
    expression_lines_[table_.expression_count] = number;
    current_ = table_.expression_count;
    expression_refused_ = false;
    ++table_.expression_count;
  }

  void frame(std::uint32_t number, const std::vector<std::string_view>& w) {
    long hold = 0;
    const bool hold_ok = w.size() == 2 && parse_int(w[1], 10, 60000, hold);
    if (!hold_ok) {
      error(number, "expected 'frame HOLD_MS' with HOLD_MS a whole number from 10 to 60000");
    }
    // The rows are read (and checked) whatever happens, so that they are not taken for other lines.
    rows_wanted_ = face::kHeight;
    frame_line_ = number;
    if (current_ >= 0) {
      frame_tried_[static_cast<std::size_t>(current_)] =
          true;  // a bad frame is its own error, not "no frame"
    }
    pending_ = face::FaceFrame{};
    pending_.hold_ms = static_cast<std::uint16_t>(hold_ok ? hold : 200);
    pending_ok_ = hold_ok;
    if (current_ < 0) {
      if (!expression_refused_) {
        error(number, "a frame outside an expression (an 'expression NAME loop|once' line goes first)");
      }
      pending_ok_ = false;
    } else if (table_.expressions[static_cast<std::size_t>(current_)].frame_count >= face::kMaxFrames) {
      error(number, "more than " + std::to_string(face::kMaxFrames) + " frames in expression '" +
                        std::string(table_.expressions[static_cast<std::size_t>(current_)].name_view()) +
                        "'");
      pending_ok_ = false;
    }
  }

  void frame_size_error(std::uint32_t line, std::size_t rows) {
    error(line, "frame has " + std::to_string(rows) + " rows, a frame is " + std::to_string(face::kHeight) +
                    " rows of " + std::to_string(face::kWidth) + " columns");
  }

  void row(std::uint32_t number, std::string_view text) {
    // Inside a frame every line is a row, except a blank line or a keyword line: those end a short frame.
    const std::vector<std::string_view> w = words(text);
    const bool keyword = !w.empty() && (w[0] == "frame" || w[0] == "expression" || w[0] == "map" ||
                                        w[0] == "event_hold_ms" || w[0] == "fault_delay_ms" ||
                                        w[0] == "close_distance_mm" || w[0] == "distance_hysteresis_mm");
    if (text.empty() || keyword) {
      frame_size_error(frame_line_, face::kHeight - rows_wanted_);
      rows_wanted_ = 0;
      line(number, text);
      return;
    }
    const std::size_t y = face::kHeight - rows_wanted_;
    --rows_wanted_;
    bool ok = true;
    for (std::size_t x = 0; x < text.size(); ++x) {
      if (text[x] != '#' && text[x] != '.') {
        error(number, "bad character '" + std::string(1, text[x]) + "' in column " + std::to_string(x + 1) +
                          " of row " + std::to_string(y + 1) + " (a row is '#' on and '.' off)");
        ok = false;
        break;
      }
    }
    if (ok && text.size() != face::kWidth) {
      error(number, "row " + std::to_string(y + 1) + " has " + std::to_string(text.size()) +
                        " columns, a frame is " + std::to_string(face::kHeight) + " rows of " +
                        std::to_string(face::kWidth) + " columns");
      ok = false;
    }
    if (ok) {
      for (std::size_t x = 0; x < face::kWidth; ++x) {
        if (text[x] == '#') {
          pending_.bitmap[y] = static_cast<std::uint16_t>(pending_.bitmap[y] | (1U << x));
        }
      }
    } else {
      pending_ok_ = false;
    }
    if (rows_wanted_ == 0 && pending_ok_) {
      face::FaceExpression& x = table_.expressions[static_cast<std::size_t>(current_)];
      x.frames[x.frame_count++] = pending_;
    }
  }

  void map(std::uint32_t number, const std::vector<std::string_view>& w) {
    if (w.size() != 3) {
      error(number, "expected 'map SITUATION EXPRESSION'");
      return;
    }
    face::Situation s{};
    if (!face::situation_from_string(w[1], s)) {
      error(number, "unknown situation '" + std::string(w[1]) +
                        "' (roaming, person_found, offering, ball_taken, evaluating_close, evaluating_far, "
                        "ball_returned, period_lost, player_lost, fault, paused)");
      return;
    }
    const auto si = static_cast<std::size_t>(s);
    if (table_.expression_of[si] != face::kNoExpression || map_failed_[si]) {
      error(number, "situation '" + std::string(w[1]) + "' is mapped twice");
      return;
    }
    const std::uint8_t e = table_.find(w[2]);
    if (e == face::kNoExpression) {
      error(number,
            "unknown expression '" + std::string(w[2]) + "' for situation '" + std::string(w[1]) + "'");
      map_failed_[si] = true;  // named once: no second error for the missing map
      return;
    }
    table_.expression_of[si] = e;
  }

  FaceTable& table_;
  bool version_seen_ = false;
  int current_ = -1;
  bool expression_refused_ = false;  // the expression frames go to; -1 = none (or a refused one)
  std::size_t rows_wanted_ = 0;
  std::uint32_t frame_line_ = 0;
  face::FaceFrame pending_;
  bool pending_ok_ = false;
  std::array<std::uint32_t, face::kMaxExpressions> expression_lines_{};
  std::array<bool, face::kMaxExpressions> frame_tried_{};
  std::array<bool, face::kSituationCount> map_failed_{};
};

}  // namespace

std::vector<FaceFileError> parse_face_text(std::string_view text, face::FaceTable& table) {
  table = face::FaceTable{};
  Parser parser(table);
  std::uint32_t number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) {
      end = text.size();
    }
    parser.line(++number, text.substr(start, end - start));
    start = end + 1;
  }
  parser.finish(number);
  return std::move(parser.errors);
}

std::vector<FaceFileError> load_face_file(const std::string& path, face::FaceTable& table) {
  if (path.empty()) {
    return parse_face_text(builtin_face_text(), table);
  }
  std::string text;
  std::string error;
  if (!files::read_regular_file(path, "face file", files::kMaxFaceFileBytes, text, error)) {
    table = face::FaceTable{};
    return {{0, std::move(error)}};
  }
  return parse_face_text(text, table);
}

std::string format_error(std::string_view file, const FaceFileError& error) {
  std::string out(file);
  if (error.line > 0) {
    out += ':' + std::to_string(error.line);
  }
  out += ": " + error.message;
  return out;
}

std::string render(const face::Bitmap& bitmap) {
  std::string out;
  for (std::uint16_t row : bitmap) {
    for (std::size_t x = 0; x < face::kWidth; ++x) {
      out += ((row >> x) & 1U) != 0 ? '#' : '.';
    }
    out += '\n';
  }
  return out;
}

}  // namespace robogame::face_file
