#include "app/recordings/recordings.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <utility>

#include "firmware/core/angles.hpp"

namespace robogame::recordings {

namespace {

// Splits at `sep` (or any whitespace when sep == ' '), keeping views into `line`.
void split(const std::string& line, char sep, std::vector<std::string>& fields) {
  fields.clear();
  if (sep == ' ') {
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i])) != 0) {
        ++i;
      }
      const std::size_t start = i;
      while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i])) == 0) {
        ++i;
      }
      if (i > start) {
        fields.emplace_back(line, start, i - start);
      }
    }
    return;
  }
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = line.find(sep, start);
    fields.emplace_back(line, start, end == std::string::npos ? std::string::npos : end - start);
    if (end == std::string::npos) {
      break;
    }
    start = end + 1;
  }
}

// Parses a whole field as a double (inf and nan accepted). Returns false on anything else.
bool to_double(const std::string& s, double& out) {
  if (s.empty()) {
    return false;
  }
  char* end = nullptr;
  errno = 0;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

// The longest range_max a recording may claim: far beyond any 2D laser scanner (the URG-04LX: 5.6 m),
// well inside a float.
constexpr double kMaxRangeM = 1000.0;

bool is_comment_or_blank(const std::string& line) {
  const auto first = line.find_first_not_of(" \t");
  return first == std::string::npos || line[first] == '#';
}

// Limits of what a recording may say: longer ranges than any laser here measures (the float in LaserScan
// would turn 1e100 into inf), times beyond the nanosecond clock's +-292 years, wheel counters beyond 2^50.
constexpr double kMaxRecordedTime = 9.0e9;    // seconds
constexpr double kMaxWheelTicks = 1.0e15;

std::string line_error(int line, const std::string& what) {
  return "line " + std::to_string(line) + ": " + what;
}

// Reads a comma-separated file row by row, skipping blank and '#' lines, and hands each row's fields to
// `on_row(line_number, fields, error)`, which returns false (with `error` set) to stop. Returns false when
// the file cannot be opened or read to its end (error says why) or a row was refused.
template <typename OnRow>
bool read_csv_rows(const std::string& path, std::string& error, OnRow on_row) {
  LineReader lines;
  if (!lines.open(path, error)) {
    return false;
  }
  std::string line;
  std::vector<std::string> fields;
  while (lines.next(line, error)) {
    if (is_comment_or_blank(line)) {
      continue;
    }
    split(line, ',', fields);
    if (!on_row(lines.line_number(), fields, error)) {
      return false;
    }
  }
  return error.empty();
}

// Whether the file is in BreezySLAM's layout, compressed or not.
bool is_dat_file(const std::string& path) {
  return path.ends_with(".dat") || path.ends_with(".dat.gz");
}

}  // namespace

bool RecordingReader::open(const std::string& path, std::string& error) {
  if (!lines_.open(path, error)) {
    return false;
  }
  dat_ = is_dat_file(path);
  have_ticks_ = false;
  pose_ = {};
  return true;
}

bool RecordingReader::next(RecordedScan& out, std::string& error) {
  error.clear();
  if (!lines_.is_open() && !lines_.failed()) {
    error = "no recording open";
    return false;
  }
  std::string line;
  while (lines_.next(line, error)) {
    if (is_comment_or_blank(line)) {
      continue;
    }
    return dat_ ? parse_dat(line, out, error) : parse_csv(line, out, error);
  }
  return false;
}

bool RecordingReader::parse_csv(const std::string& line, RecordedScan& out, std::string& error) {
  static thread_local std::vector<std::string> f;
  split(line, ',', f);
  if (f.size() < 8) {
    error = line_error(line_number(), "expected at least 8 fields, got " + std::to_string(f.size()));
    return false;
  }
  double t = 0.0;
  double angle_min = 0.0;
  double increment = 0.0;
  double range_min = 0.0;
  double range_max = 0.0;
  double n = 0.0;
  if (!to_double(f[0], t) || !std::isfinite(t) || std::abs(t) > kMaxRecordedTime) {
    error = line_error(line_number(), "bad t '" + f[0] + "'");
    return false;
  }
  if (!to_double(f[3], angle_min) || !to_double(f[4], increment) || !to_double(f[5], range_min) ||
      !to_double(f[6], range_max) || !to_double(f[7], n)) {
    error = line_error(line_number(), "bad scan geometry fields 4-8");
    return false;
  }
  if (n < 1 || n > static_cast<double>(core::kMaxBeams) || n != std::floor(n)) {
    error =
        line_error(line_number(), "beam count " + f[7] + " outside 1.." + std::to_string(core::kMaxBeams));
    return false;
  }
  const auto count = static_cast<std::size_t>(n);
  // The geometry a scan can have: a fan of at most one turn from a finite start, ranges 0 <= min < max.
  if (!std::isfinite(angle_min) || std::fabs(angle_min) > core::kTwoPi) {
    error = line_error(line_number(), "angle_min " + f[3] + " is not a finite angle within one turn");
    return false;
  }
  if (!std::isfinite(increment) || !(increment > 0.0) ||
      increment * static_cast<double>(count - 1) > core::kTwoPi * (1.0 + 1e-9)) {
    error = line_error(line_number(), "angle increment " + f[4] + " is not positive with the " + f[7] +
                                          " beams spanning at most one turn");
    return false;
  }
  if (!std::isfinite(range_min) || !(range_min >= 0.0) || !std::isfinite(range_max) ||
      !(range_max > range_min) || range_max > kMaxRangeM) {
    error = line_error(line_number(), "range_min " + f[5] + " and range_max " + f[6] +
                                          " are not 0 <= range_min < range_max <= " +
                                          std::to_string(static_cast<int>(kMaxRangeM)) + " m");
    return false;
  }
  if (f.size() != 8 + count) {
    error = line_error(line_number(), "expected " + std::to_string(8 + count) + " fields for " + f[7] +
                                          " beams, got " + std::to_string(f.size()));
    return false;
  }
  out.t_text = f[0];
  out.t = t;
  out.has_odometry = false;
  out.odometry = {};
  core::LaserScan& s = out.scan;
  s.stamp = core::time_from_ns(static_cast<std::int64_t>(std::llround(t * 1e9)));
  s.angle_min = angle_min;
  s.angle_increment = increment;
  s.range_min = static_cast<float>(range_min);
  s.range_max = static_cast<float>(range_max);
  s.count = static_cast<std::uint16_t>(count);
  for (std::size_t i = 0; i < count; ++i) {
    double r = 0.0;
    if (!to_double(f[8 + i], r) || (std::isfinite(r) && r > kMaxRangeM)) {
      error = line_error(line_number(), "bad range '" + f[8 + i] + "' at beam " + std::to_string(i));
      return false;
    }
    // inf, nan, 0 and (as in the .dat layout) negative values are "no return".
    s.ranges[i] = std::isfinite(r) && r > 0.0 ? static_cast<float>(r) : 0.0F;
  }
  return true;
}

bool RecordingReader::parse_dat(const std::string& line, RecordedScan& out, std::string& error) {
  constexpr std::size_t kBeams = 682;
  constexpr std::size_t kHeader = 25;
  static thread_local std::vector<std::string> f;
  split(line, ' ', f);
  if (f.size() != kHeader + kBeams) {
    error = line_error(line_number(), "expected " + std::to_string(kHeader + kBeams) + " fields, got " +
                                          std::to_string(f.size()));
    return false;
  }
  double t_us = 0.0;
  double left = 0.0;
  double right = 0.0;
  if (!to_double(f[0], t_us) || !to_double(f[2], left) || !to_double(f[3], right) || !std::isfinite(t_us) ||
      std::abs(t_us) > kMaxRecordedTime * 1e6 || !std::isfinite(left) || !std::isfinite(right) ||
      std::abs(left) > kMaxWheelTicks || std::abs(right) > kMaxWheelTicks) {
    error = line_error(line_number(), "bad timestamp or wheel ticks");
    return false;
  }
  if (have_ticks_) {
    const double metres_per_tick = core::kTwoPi * kBreezyWheelRadius / kBreezyTicksPerTurn;
    const double dl = (left - last_left_) * metres_per_tick;
    const double dr = (right - last_right_) * metres_per_tick;
    const double forward = 0.5 * (dl + dr);
    const double turn = (dr - dl) / (2.0 * kBreezyHalfAxle);
    const double mid = pose_.heading + 0.5 * turn;
    pose_.position += core::Vec2{forward * std::cos(mid), forward * std::sin(mid)};
    pose_.heading = core::wrap_angle(pose_.heading + turn);
  }
  have_ticks_ = true;
  last_left_ = left;
  last_right_ = right;

  out.t = t_us * 1e-6;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", out.t);
  out.t_text = buf;
  out.has_odometry = true;
  // The laser sits ahead of the axle: report the laser's pose so that the scan can be used as is.
  out.odometry = pose_.compose({kBreezyLaserOffset, 0.0, 0.0});
  core::LaserScan& s = out.scan;
  s.stamp = core::time_from_ns(static_cast<std::int64_t>(std::llround(t_us * 1e3)));
  s.angle_min = -2.08621;
  s.angle_increment = 0.00613592;
  s.range_min = 0.02F;
  s.range_max = 5.6F;
  s.count = kBeams;
  for (std::size_t i = 0; i < kBeams; ++i) {
    double mm = 0.0;
    if (!to_double(f[kHeader + i], mm) || !std::isfinite(mm) || mm > kMaxRangeM * 1e3) {
      error = line_error(line_number(), "bad range '" + f[kHeader + i] + "' at beam " + std::to_string(i));
      return false;
    }
    s.ranges[i] = mm > 0.0 ? static_cast<float>(mm * 1e-3) : 0.0F;
  }
  return true;
}

bool OdometryTable::load(const std::string& path, std::string& error) {
  t_.clear();
  pose_.clear();
  return read_csv_rows(path, error, [&](int n, const std::vector<std::string>& fields, std::string& err) {
    double t = 0.0;
    double x = 0.0;
    double y = 0.0;
    double h = 0.0;
    if (fields.size() != 4 || !to_double(fields[0], t) || !to_double(fields[1], x) ||
        !to_double(fields[2], y) || !to_double(fields[3], h) || !std::isfinite(t + x + y + h)) {
      err = path + ": " + line_error(n, "expected t,x,y,heading (four finite numbers)");
      return false;
    }
    if (!t_.empty() && t < t_.back()) {
      err = path + ": " + line_error(n, "time goes backwards");
      return false;
    }
    t_.push_back(t);
    pose_.emplace_back(x, y, h);
    return true;
  });
}

std::optional<core::Pose2> OdometryTable::at(double t) const {
  if (t_.empty()) {
    return std::nullopt;
  }
  if (t <= t_.front()) {
    return pose_.front();
  }
  if (t >= t_.back()) {
    return pose_.back();
  }
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const auto i = static_cast<std::size_t>(it - t_.begin());
  const double span = t_[i] - t_[i - 1];
  const double w = span > 0.0 ? (t - t_[i - 1]) / span : 0.0;
  const core::Pose2& a = pose_[i - 1];
  const core::Pose2& b = pose_[i];
  return core::Pose2{a.position + (b.position - a.position) * w,
                     core::wrap_angle(a.heading + w * core::angle_difference(b.heading, a.heading))};
}

namespace {

// load_positions and load_labels: with_returns reads the labels' optional fifth column.
bool load_position_rows(const std::string& path, std::vector<PositionRow>& rows, std::string& error,
                        bool with_returns) {
  rows.clear();
  std::map<std::pair<double, long>, int> first_line;  // (t, id) -> the line it was first seen on
  return read_csv_rows(path, error, [&](int n, const std::vector<std::string>& fields, std::string& err) {
    PositionRow r;
    double id = 0.0;
    if (fields.size() < 4 || !to_double(fields[0], r.t) || !to_double(fields[1], id) ||
        !to_double(fields[2], r.x) || !to_double(fields[3], r.y) || !std::isfinite(r.t + id + r.x + r.y)) {
      if (n == 1 && fields.size() >= 4 && !to_double(fields[0], r.t)) {
        return true;  // a header line without '#'
      }
      err = path + ": " + line_error(n, "expected t,id,x,y,... with numbers");
      return false;
    }
    r.id = std::lround(id);
    if (with_returns && fields.size() >= 5) {
      double returns = 0.0;
      if (!to_double(fields[4], returns) || !(returns >= 0.0 && returns <= 1e6) ||
          returns != std::floor(returns)) {
        err = path + ": " +
              line_error(n, "returns (fifth column) '" + fields[4] + "' is not a whole number >= 0");
        return false;
      }
      r.returns = static_cast<int>(returns);
    }
    // One position per id and scan: a second one would be scored as a second person or a second track.
    const auto [at, fresh] = first_line.emplace(std::make_pair(r.t, r.id), n);
    if (!fresh) {
      err = path + ": " +
            line_error(n, "id " + std::to_string(r.id) + " at t " + fields[0] + " again (first on line " +
                              std::to_string(at->second) + ")");
      return false;
    }
    rows.push_back(r);
    return true;
  });
}

}  // namespace

bool load_positions(const std::string& path, std::vector<PositionRow>& rows, std::string& error) {
  return load_position_rows(path, rows, error, false);
}

bool load_labels(const std::string& path, std::vector<PositionRow>& rows, std::string& error) {
  return load_position_rows(path, rows, error, true);
}

bool load_leg_labels(const std::string& path, std::vector<PositionRow>& rows, std::string& error) {
  rows.clear();
  return read_csv_rows(path, error, [&](int n, const std::vector<std::string>& fields, std::string& err) {
    PositionRow r;
    if (fields.size() != 3 || !to_double(fields[0], r.t) || !to_double(fields[1], r.x) ||
        !to_double(fields[2], r.y) || !std::isfinite(r.t + r.x + r.y)) {
      err = path + ": " + line_error(n, "expected t,x,y with numbers");
      return false;
    }
    rows.push_back(r);
    return true;
  });
}

}  // namespace robogame::recordings
