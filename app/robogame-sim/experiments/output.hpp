#pragma once
// Small writers for the experiments' data files: CSV rows and a flat JSON object, and the figure scripts'
// invocation. Everything is written to a temporary name and renamed, so a reader never sees half a file.

#include <sstream>
#include <string>
#include <vector>

namespace robogame::sim {

// Writes text to path atomically (path.tmp then rename). Returns false with a message in error on failure.
bool write_file(const std::string& path, const std::string& text, std::string& error);

// Creates the folder and its parents. Returns false with a message on failure.
bool make_folder(const std::string& path, std::string& error);

// A JSON object built key by key (numbers, strings, raw JSON values), for the experiments' summaries.
class JsonObject {
 public:
  JsonObject& number(const std::string& key, double value);
  JsonObject& integer(const std::string& key, long long value);
  JsonObject& string(const std::string& key, const std::string& value);
  JsonObject& raw(const std::string& key, const std::string& json);
  std::string str() const;

 private:
  void key(const std::string& k);
  std::ostringstream out_;
  bool first_ = true;
};

// Formats a double for data files (up to 6 significant digits, no locale). Returns the text.
std::string fmt_num(double v);

// Runs scripts/<script> with /usr/bin/python3 (Debian's matplotlib) on the data folder. Returns true when the
// script succeeded; false (with a message) when python or matplotlib is missing or the script failed: the
// data files stay valid either way.
bool draw_figures(const std::string& script, const std::string& folder, std::string& error);

}  // namespace robogame::sim
