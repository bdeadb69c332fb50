#pragma once
// The face file (format in config/face.txt, docs/head.md): text art frames, 16 x 8, '#' on and '.' off,
// grouped into named expressions, and the map from game situations to expressions. Parsed at start-up
// into firmware/face's fixed table; the firmware never reads it.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/face/face.hpp"

namespace robogame::face_file {

struct FaceFileError {
  std::uint32_t line = 0;  // 1-based, 0 when the problem is the file as a whole
  std::string message;
};

// The name the built-in copy is reported under in errors and by the tools.
inline constexpr std::string_view kBuiltinName = "config/face.txt (built in)";

// The shipped config/face.txt as compiled into the program. Never fails.
std::string_view builtin_face_text();

// Parses `text` into `table`. Returns every problem found (wrong frame size, bad character, unknown
// expression or situation, missing map, ...), one each; the table is only meaningful when none.
std::vector<FaceFileError> parse_face_text(std::string_view text, face::FaceTable& table);

// Reads and parses a file; "" means the built-in copy. An unreadable file is one error with line 0.
std::vector<FaceFileError> load_face_file(const std::string& path, face::FaceTable& table);

// "FILE:LINE: message" (LINE left out when 0).
std::string format_error(std::string_view file, const FaceFileError& error);

// The 8 lines of a frame as text art, '#' on and '.' off, each ending in '\n'.
std::string render(const face::Bitmap& bitmap);

}  // namespace robogame::face_file
