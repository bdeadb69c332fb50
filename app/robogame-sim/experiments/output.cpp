#include "app/robogame-sim/experiments/output.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace robogame::sim {

bool write_file(const std::string& path, const std::string& text, std::string& error) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      error = "cannot write " + tmp;
      return false;
    }
    out << text;
    if (!out.flush()) {
      error = "cannot write " + tmp;
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    error = "cannot rename " + tmp + " to " + path + ": " + ec.message();
    return false;
  }
  return true;
}

bool make_folder(const std::string& path, std::string& error) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) {
    error = "cannot create folder " + path + ": " + ec.message();
    return false;
  }
  return true;
}

std::string fmt_num(double v) {
  if (!std::isfinite(v)) {
    return "null";
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string json_file_text(const json::Object& value) {
  return json::json_text(value, 2) + "\n";
}

bool draw_figures(const std::string& script, const std::string& folder, std::string& error) {
  const char* dir = std::getenv("ROBOGAME_SCRIPTS");
  const std::string scripts = dir != nullptr ? dir : std::string(ROBOGAME_SOURCE_DIR) + "/scripts";
  const std::string path = scripts + "/" + script;
  if (!std::filesystem::exists("/usr/bin/python3")) {
    error = "no /usr/bin/python3: figures not drawn (scripts/setup installs python3-matplotlib)";
    return false;
  }
  std::fflush(stdout);  // our lines first, then the script's
  const std::string cmd = "/usr/bin/python3 '" + path + "' '" + folder + "'";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    error = "figure script failed: " + cmd;
    return false;
  }
  return true;
}

}  // namespace robogame::sim
