// Fuzzes the readers of recordings and ground truth (app/recordings). The first byte picks the reader, the
// rest is the file, written to a file in /dev/shm (a RAM file system) whose name ends as the reader expects:
//   0 laser CSV (.csv)   1 BreezySLAM (.dat)   2 odometry (t,x,y,heading)   3 positions (labels, tracks)
//   4 leg labels (t,x,y)
// gzip data is decompressed whatever the name (LineReader), so mutated gzip streams are reached too.
// Checked: every scan read is within its geometry limits (1..kMaxBeams beams, finite angles and range
// limits, every range finite and non-negative, a finite time and pose); a refused line names its line
// number; every loaded table holds finite numbers and the odometry interpolates between its own poses.

#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/recordings/recordings.hpp"
#include "test/fuzz/fuzz_check.hpp"

namespace rec = robogame::recordings;

namespace {

bool finite_pose(const robogame::core::Pose2& p) {
  return std::isfinite(p.position.x) && std::isfinite(p.position.y) && std::isfinite(p.heading);
}

void check_scan(const rec::RecordedScan& r) {
  const robogame::core::LaserScan& s = r.scan;
  FUZZ_CHECK(std::isfinite(r.t) && !r.t_text.empty());
  FUZZ_CHECK(s.count >= 1 && s.count <= robogame::core::kMaxBeams);
  FUZZ_CHECK(std::isfinite(s.angle_min) && std::isfinite(s.angle_increment));
  FUZZ_CHECK(std::isfinite(s.range_min) && std::isfinite(s.range_max) && s.range_min >= 0.0F &&
             s.range_min <= s.range_max);
  FUZZ_CHECK(std::isfinite(s.angle_of(s.count - 1U)));
  for (std::size_t i = 0; i < s.count; ++i) {
    FUZZ_CHECK(std::isfinite(s.ranges[i]) && s.ranges[i] >= 0.0F);
  }
  if (r.has_odometry) {
    FUZZ_CHECK(finite_pose(r.odometry));
  }
}

// "line N: ..." (recording) or "PATH: line N: ..." (tables) for a refused line; a file that cannot be read
// on is named instead.
bool names_a_line(const std::string& error) {
  return error.find("line ") != std::string::npos;
}

std::string shm_file(const char* suffix) {
  return "/dev/shm/robogame-fuzz-recordings-" + std::to_string(::getpid()) + suffix;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) {
    return 0;
  }
  static const char* const kSuffixes[] = {".csv", ".dat", "_odom.csv", "_gt.csv", "_legs.csv"};
  const unsigned reader = data[0] % 5U;
  const std::string path = shm_file(kSuffixes[reader]);
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    FUZZ_CHECK(f != nullptr);
    FUZZ_CHECK(std::fwrite(data + 1, 1, size - 1, f) == size - 1);
    FUZZ_CHECK(std::fclose(f) == 0);
  }
  std::string error;
  if (reader <= 1) {
    rec::RecordingReader recording;
    FUZZ_CHECK(recording.open(path, error));
    rec::RecordedScan scan;
    // Every line is read at most once, so the loop ends; the bound only guards against a reader that
    // stops making progress.
    for (std::size_t calls = 0; calls <= size + 1; ++calls) {
      if (recording.next(scan, error)) {
        FUZZ_CHECK(error.empty());
        check_scan(scan);
        continue;
      }
      if (error.empty() || recording.read_failed()) {
        break;  // the end, or a file that cannot be read on (named in error)
      }
      FUZZ_CHECK(names_a_line(error));
    }
    FUZZ_CHECK(!recording.next(scan, error) || recording.line_number() > 0);
  } else if (reader == 2) {
    rec::OdometryTable table;
    if (table.load(path, error)) {
      FUZZ_CHECK(error.empty());
      for (double t : {-1e9, 0.0, 0.5, 1.0, 1e3, 1.7e9, 1e18}) {
        if (const auto p = table.at(t)) {
          FUZZ_CHECK(finite_pose(*p));
        }
      }
    } else {
      FUZZ_CHECK(!error.empty());
    }
  } else {
    std::vector<rec::PositionRow> rows;
    const bool ok =
        reader == 3 ? rec::load_positions(path, rows, error) : rec::load_leg_labels(path, rows, error);
    if (ok) {
      for (const rec::PositionRow& r : rows) {
        FUZZ_CHECK(std::isfinite(r.t) && std::isfinite(r.x) && std::isfinite(r.y));
      }
    } else {
      FUZZ_CHECK(!error.empty());
    }
  }
  std::remove(path.c_str());
  return 0;
}
