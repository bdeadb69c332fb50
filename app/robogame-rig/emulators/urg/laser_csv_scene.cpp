#include "app/robogame-rig/emulators/urg/laser_csv_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <sstream>

#include "app/recordings/line_reader.hpp"

namespace robogame::rig {

bool LaserCsvScene::load(const std::string& path) {
  recordings::LineReader lines;
  if (!lines.open(path, error_)) {
    return false;
  }
  constexpr double kRadPerStep = 2.0 * std::numbers::pi / 1024.0;
  constexpr int kFront = 384;
  std::string line;
  double t0 = 0.0;
  while (lines.next(line, error_)) {
    if (line.empty() || line[0] == '#') {
      continue;
    }
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) {
      fields.push_back(f);
    }
    if (fields.size() < 8) {
      continue;
    }
    char* end = nullptr;
    const double t = std::strtod(fields[0].c_str(), &end);
    if (end == fields[0].c_str()) {
      continue;  // a header line
    }
    const double angle_min = std::strtod(fields[3].c_str(), nullptr);
    const double inc = std::strtod(fields[4].c_str(), nullptr);
    const auto n = static_cast<std::size_t>(std::strtol(fields[7].c_str(), nullptr, 10));
    if (fields.size() < 8 + n || inc == 0.0) {
      continue;
    }
    std::vector<std::uint32_t> steps(UrgEmulator::kSteps, 0);
    for (std::size_t s = 0; s < steps.size(); ++s) {
      const double angle = (static_cast<double>(s) - kFront) * kRadPerStep;
      const double idx = std::round((angle - angle_min) / inc);
      if (idx < 0 || idx >= static_cast<double>(n)) {
        continue;
      }
      const double r = std::strtod(fields[8 + static_cast<std::size_t>(idx)].c_str(), nullptr);
      if (std::isfinite(r) && r >= 0.02 && r <= 5.6) {
        steps[s] = static_cast<std::uint32_t>(std::lround(r * 1000.0));
      }
    }
    if (times_ms_.empty()) {
      t0 = t;
    }
    times_ms_.push_back((t - t0) * 1000.0);
    steps_.push_back(std::move(steps));
  }
  if (!error_.empty()) {
    return false;  // truncated or unreadable: a scene cut short is not played
  }
  if (times_ms_.empty()) {
    error_ = "no scan in " + path;
    return false;
  }
  return true;
}

void LaserCsvScene::fill(std::uint32_t timestamp_ms, std::span<std::uint32_t> ranges_mm) const {
  if (times_ms_.empty()) {
    return;
  }
  const double period = times_ms_.back() + 100.0;
  const double t = std::fmod(static_cast<double>(timestamp_ms), period);
  const auto it = std::upper_bound(times_ms_.begin(), times_ms_.end(), t);
  const std::size_t i = it == times_ms_.begin() ? 0 : static_cast<std::size_t>(it - times_ms_.begin()) - 1;
  const auto& s = steps_[i];
  std::copy_n(s.begin(), std::min(s.size(), ranges_mm.size()), ranges_mm.begin());
}

}  // namespace robogame::rig
