// robogame-tool score-tracks: CLEAR MOT scores of a tracks CSV against hand labels.

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/cli/cli.hpp"
#include "app/recordings/clear_mot.hpp"
#include "app/recordings/recordings.hpp"
#include "app/robogame-tool/command.hpp"

namespace robogame::tool {
namespace {

constexpr const char* kDescription =
    "CLEAR MOT (matches, misses, false positives, identity switches, MOTP, MOTA) with a match gate of\n"
    "M metres (0.75). A label belongs to the latest scan whose t is not after its own; the scan times are\n"
    "read from --scans. Without --scans they are the tracks' times, and a label more than 0.1 s after\n"
    "the latest of them is taken to belong to a scan without tracks. Files whose names end in .gz are\n"
    "read gzip-compressed. --from-first-seen S adds to the line the labels and matches counting only\n"
    "labels at least S seconds after their id's first label (the scores themselves count every label),\n"
    "and the same for the labels the scan shows: a fifth column of the truth file (robogame-sim record\n"
    "writes the returns on the person's legs there) below --min-returns N (1) leaves a label out of it.\n"
    "A truth file without labels, a --scans file without scans and an id twice in one scan (tracks or\n"
    "labels) are errors (exit 1): there is nothing to score, or the score would not mean what it says.";

struct ScoreOptions {
  std::string tracks_path;
  std::string truth_path;
  std::string scans_path;
  double gate = 0.75;
  double from_first_seen = -1.0;  // not asked for
  int min_returns = 1;
};

int run_score(const ScoreOptions& o) {
  const std::string& tracks_path = o.tracks_path;
  const std::string& truth_path = o.truth_path;
  const std::string& scans_path = o.scans_path;
  const double gate = o.gate;
  const double from_first_seen = o.from_first_seen;
  std::string error;
  std::vector<recordings::PositionRow> tracks;
  std::vector<recordings::PositionRow> labels;
  if (!recordings::load_positions(tracks_path, tracks, error) ||
      !recordings::load_labels(truth_path, labels, error)) {
    std::fprintf(stderr, "score-tracks: %s\n", error.c_str());
    return 1;
  }
  if (labels.empty()) {
    std::fprintf(stderr, "score-tracks: %s: no labels (t,id,x,y lines): nothing to score against\n",
                 truth_path.c_str());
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
  if (scan_times.empty()) {
    std::fprintf(stderr, "score-tracks: %s: no scan could be read: nothing to score\n", scans_path.c_str());
    return 1;
  }
  const recordings::ClearMotResult r = recordings::score_clear_mot(
      scan_times, tracks, labels, gate, std::max(from_first_seen, 0.0), o.min_returns);
  std::printf(
      "frames %zu labels %zu matches %zu misses %zu false_positives %zu id_switches %zu motp %.4f m "
      "mota %.4f",
      r.frames, r.labels, r.matches, r.misses, r.false_positives, r.id_switches, r.motp, r.mota);
  if (from_first_seen >= 0.0) {
    std::printf(
        " from_first_seen %.1f s: labels %zu matches %zu seen (returns >= %d): labels %zu matches %zu",
        from_first_seen, r.settled_labels, r.settled_matches, o.min_returns, r.seen_settled_labels,
        r.seen_settled_matches);
  }
  std::printf("\n");
  return 0;
}

CommandRun setup_score(CLI::App& command) {
  auto o = std::make_shared<ScoreOptions>();
  command.footer(kDescription);
  command.add_option("--tracks", o->tracks_path, "the tracks CSV (robogame-tool track)")
      ->option_text("TRACKS.csv")
      ->required();
  command.add_option("--truth", o->truth_path, "the labels: t,id,x,y")->option_text("GT.csv")->required();
  command.add_option("--scans", o->scans_path, "the recording, for its scan times")->option_text("FILE");
  command.add_option("--gate", o->gate, "the match gate in metres (default 0.75)")
      ->option_text("M")
      ->check(cli::number_in(0.0, 1000.0, "a distance in metres", true));
  command
      .add_option("--from-first-seen", o->from_first_seen,
                  "also count labels at least S seconds after their id's first label")
      ->option_text("S")
      ->check(cli::number_in(0.0, 1e9, "a number of seconds"));
  command
      .add_option("--min-returns", o->min_returns,
                  "a label with fewer returns on the legs (fifth truth column) is not in the seen share")
      ->option_text("N")
      ->check(cli::number_in(0.0, 1e6, "a number of returns"));
  return [o] { return run_score(*o); };
}

const CommandRegistration kRegistration{
    {"score-tracks", "CLEAR MOT scores of a tracks CSV against labels", setup_score}};

}  // namespace
}  // namespace robogame::tool
