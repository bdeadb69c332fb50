// robogame-tool score-tracks: CLEAR MOT scores of a tracks CSV against hand labels.

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/recordings/clear_mot.hpp"
#include "app/recordings/recordings.hpp"
#include "app/robogame-tool/command.hpp"

namespace robogame::tool {
namespace {

constexpr const char* kUsage =
    "usage: robogame-tool score-tracks --tracks TRACKS.csv --truth GT.csv [--scans FILE] [--gate M]\n"
    "                                  [--from-first-seen S]\n"
    "  CLEAR MOT (matches, misses, false positives, identity switches, MOTP, MOTA) with a match gate of\n"
    "  M metres (0.75). A label belongs to the latest scan whose t is not after its own; the scan times are\n"
    "  read from --scans. Without --scans they are the tracks' times, and a label more than 0.1 s after\n"
    "  the latest of them is taken to belong to a scan without tracks. Files whose names end in .gz are\n"
    "  read gzip-compressed. --from-first-seen S adds to the line the labels and matches counting only\n"
    "  labels at least S seconds after their id's first label (the scores themselves count every label).\n";

int run_score(std::span<const std::string_view> args) {
  std::string tracks_path;
  std::string truth_path;
  std::string scans_path;
  double gate = 0.75;
  double from_first_seen = -1.0;  // not asked for
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (i + 1 >= args.size()) {
      std::fprintf(stderr, "score-tracks: option '%.*s' needs a value\n%s", static_cast<int>(a.size()),
                   a.data(), kUsage);
      return 2;
    }
    const std::string value(args[++i]);
    if (a == "--tracks") {
      tracks_path = value;
    } else if (a == "--truth") {
      truth_path = value;
    } else if (a == "--scans") {
      scans_path = value;
    } else if (a == "--gate") {
      char* end = nullptr;
      gate = std::strtod(value.c_str(), &end);
      if (end != value.c_str() + value.size() || !(gate > 0.0)) {
        std::fprintf(stderr, "score-tracks: --gate needs a positive number, got '%s'\n", value.c_str());
        return 2;
      }
    } else if (a == "--from-first-seen") {
      char* end = nullptr;
      from_first_seen = std::strtod(value.c_str(), &end);
      if (end != value.c_str() + value.size() || !(from_first_seen >= 0.0)) {
        std::fprintf(stderr, "score-tracks: --from-first-seen needs a number of seconds >= 0, got '%s'\n",
                     value.c_str());
        return 2;
      }
    } else {
      std::fprintf(stderr, "score-tracks: unknown option '%.*s'\n%s", static_cast<int>(a.size()), a.data(),
                   kUsage);
      return 2;
    }
  }
  if (tracks_path.empty() || truth_path.empty()) {
    std::fprintf(stderr, "score-tracks: --tracks and --truth are required\n%s", kUsage);
    return 2;
  }
  std::string error;
  std::vector<recordings::PositionRow> tracks;
  std::vector<recordings::PositionRow> labels;
  if (!recordings::load_positions(tracks_path, tracks, error) ||
      !recordings::load_positions(truth_path, labels, error)) {
    std::fprintf(stderr, "score-tracks: %s\n", error.c_str());
    return 1;
  }
  std::vector<double> scan_times;
  if (!scans_path.empty()) {
    recordings::RecordingReader reader;
    if (!reader.open(scans_path, error)) {
      std::fprintf(stderr, "score-tracks: %s\n", error.c_str());
      return 1;
    }
    recordings::RecordedScan scan;
    for (;;) {
      if (reader.next(scan, error)) {
        scan_times.push_back(scan.t);
      } else if (error.empty()) {
        break;
      } else if (reader.read_failed()) {
        std::fprintf(stderr, "score-tracks: %s\n", error.c_str());
        return 1;
      }
    }
  } else {
    for (const auto& t : tracks) {
      scan_times.push_back(t.t);
    }
    std::sort(scan_times.begin(), scan_times.end());
    scan_times.erase(std::unique(scan_times.begin(), scan_times.end()), scan_times.end());
    std::vector<double> extra;
    for (const auto& l : labels) {
      const auto it = std::upper_bound(scan_times.begin(), scan_times.end(), l.t);
      if (it == scan_times.begin() || l.t - *(it - 1) > 0.1) {
        extra.push_back(l.t);
      }
    }
    scan_times.insert(scan_times.end(), extra.begin(), extra.end());
    std::sort(scan_times.begin(), scan_times.end());
  }
  std::sort(scan_times.begin(), scan_times.end());
  const recordings::ClearMotResult r =
      recordings::score_clear_mot(scan_times, tracks, labels, gate, std::max(from_first_seen, 0.0));
  std::printf(
      "frames %zu labels %zu matches %zu misses %zu false_positives %zu id_switches %zu motp %.4f m "
      "mota %.4f",
      r.frames, r.labels, r.matches, r.misses, r.false_positives, r.id_switches, r.motp, r.mota);
  if (from_first_seen >= 0.0) {
    std::printf(" from_first_seen %.1f s: labels %zu matches %zu", from_first_seen, r.settled_labels,
                r.settled_matches);
  }
  std::printf("\n");
  return 0;
}

const CommandRegistration kRegistration{
    {"score-tracks", "CLEAR MOT scores of a tracks CSV against labels", run_score}};

}  // namespace
}  // namespace robogame::tool
