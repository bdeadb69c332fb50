#pragma once
// Reading laser recordings and ground truth from disk for the offline tools and the tests (never used by
// firmware/): the "laser CSV" layout, BreezySLAM's .dat layout, odometry and track/label CSVs. Every
// reader takes plain files and gzip-compressed ones (name ending in ".gz") alike (LineReader).

#include <optional>
#include <string>
#include <vector>

#include "app/recordings/line_reader.hpp"
#include "firmware/core/laser_scan.hpp"
#include "firmware/core/pose2.hpp"

namespace robogame::recordings {

struct RecordedScan {
  std::string t_text;  // the scan's time exactly as written in the file
  double t = 0.0;      // seconds
  core::LaserScan scan;
  bool has_odometry = false;  // the file itself carried the base pose (BreezySLAM)
  core::Pose2 odometry;
};

// Reads one recording scan by scan. Two layouts, chosen by open():
//  - laser CSV (test/data/laser/README.md): t,t_header,frame,angle_min,angle_increment,range_min,
//    range_max,n,r_0..r_{n-1}; inf/nan/0 and negative ranges become "no return" (0); a line with
//    non-finite angles, range limits outside 0 <= range_min <= range_max <= 1000 m or a range beyond
//    1000 m is refused;
//  - BreezySLAM .dat (file name ending in .dat or .dat.gz): timestamp_us, 24 odometry/header fields
//    (3rd and 4th are left/right wheel ticks), 682 ranges in mm (0 = no return), beam 0 at -120 deg,
//    counter-clockwise (checked against the rotation seen while the robot turns); odometry integrated
//    from the wheel ticks. A non-finite time, wheel counter or range (or one beyond 1000 m) is refused.
class RecordingReader {
 public:
  RecordingReader() = default;
  RecordingReader(const RecordingReader&) = delete;
  RecordingReader& operator=(const RecordingReader&) = delete;
  ~RecordingReader() = default;

  // Opens `path`. Returns false with `error` set when the file cannot be opened.
  bool open(const std::string& path, std::string& error);
  // Reads the next scan into `out`. Returns true on success; false at the end (error empty), on a bad
  // line (error names the line and the field; the reader stays usable and the next call reads on), or
  // when the file cannot be read on (error names the file; read_failed() is true and later calls return
  // false with error empty).
  bool next(RecordedScan& out, std::string& error);
  bool read_failed() const { return lines_.failed(); }
  int line_number() const { return lines_.line_number(); }

 private:
  bool parse_csv(const std::string& line, RecordedScan& out, std::string& error);
  bool parse_dat(const std::string& line, RecordedScan& out, std::string& error);

  LineReader lines_;
  bool dat_ = false;
  // BreezySLAM odometry integration state.
  bool have_ticks_ = false;
  double last_left_ = 0.0;
  double last_right_ = 0.0;
  core::Pose2 pose_;
};

// BreezySLAM's robot (Mines Rover): wheel radius 77 mm, half axle 165 mm, 4000 ticks per wheel turn
// (BreezySLAM converts ticks to degrees as ticks * 180 / 2000), laser 145 mm ahead of the axle.
inline constexpr double kBreezyWheelRadius = 0.077;
inline constexpr double kBreezyHalfAxle = 0.165;
inline constexpr double kBreezyTicksPerTurn = 2000.0;
inline constexpr double kBreezyLaserOffset = 0.145;

// Odometry file: lines `t,x,y,heading` (seconds, metres, radians; '#' comments), sorted by t.
class OdometryTable {
 public:
  // Loads the file. Returns false with `error` (file, line) on a bad file.
  bool load(const std::string& path, std::string& error);
  // The pose at time t, interpolated linearly (heading along the short way) and held at the ends.
  // Returns nullopt when the table is empty.
  std::optional<core::Pose2> at(double t) const;

 private:
  std::vector<double> t_;
  std::vector<core::Pose2> pose_;
};

// One row of a labels (t,id,x,y) or tracks (t,track_id,x,y,vx,vy,heading) CSV.
struct PositionRow {
  double t = 0.0;
  long id = 0;
  double x = 0.0;
  double y = 0.0;
  // Labels only (load_labels): the scan's returns on the person's legs from a fifth column (robogame-sim
  // record writes it), -1 when the file has none.
  int returns = -1;
};

// Reads the first four columns of every non-comment line. Returns false with `error` on a bad line.
bool load_positions(const std::string& path, std::vector<PositionRow>& rows, std::string& error);
// The same for a labels file, also reading a fifth column `returns` where a line has one (a whole number
// >= 0). Returns false with `error` on a bad line.
bool load_labels(const std::string& path, std::vector<PositionRow>& rows, std::string& error);

// Reads a leg labels file (t,x,y per line: a leg's centre in the laser frame, t = the scan it labels) into
// rows with id 0. Returns false with `error` on a bad line.
bool load_leg_labels(const std::string& path, std::vector<PositionRow>& rows, std::string& error);

}  // namespace robogame::recordings
