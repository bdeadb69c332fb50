#pragma once
// Small writers for the experiments' data files: CSV rows and JSON summaries (nlohmann-json), and the figure
// scripts' invocation. Everything is written to a temporary name and renamed, so a reader never sees half a
// file.

#include <sstream>
#include <string>
#include <vector>

#include "app/json/json_text.hpp"

namespace robogame::sim {

// Writes text to path atomically (path.tmp then rename). Returns false with a message in error on failure.
bool write_file(const std::string& path, const std::string& text, std::string& error);

// Creates the folder and its parents. Returns false with a message on failure.
bool make_folder(const std::string& path, std::string& error);

// A summary's text for a .json file: pretty-printed (two spaces), newline-terminated, with the project's
// one escaping policy (app/json/json_text.hpp).
std::string json_file_text(const json::Object& value);

// Formats a double for data files (up to 6 significant digits, no locale). Returns the text.
std::string fmt_num(double v);

// Runs scripts/<script> with /usr/bin/python3 (Debian's matplotlib) on the data folder. Returns true when the
// script succeeded; false (with a message) when python or matplotlib is missing or the script failed: the
// data files stay valid either way.
bool draw_figures(const std::string& script, const std::string& folder, std::string& error);

}  // namespace robogame::sim
