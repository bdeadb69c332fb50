// robogame-tool follow-nearest: the simplest baseline for the person tracker. Each scan, the nearest
// cluster of returns of person size is "the person" (one track, id 1): no classifier, no filter, no memory.
// Scored like the tracker (score-tracks), it shows what the tracker's machinery adds.

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "app/recordings/recordings.hpp"
#include "app/robogame-tool/command.hpp"
#include "firmware/core/beam_trig.hpp"
#include "firmware/perception/leg_detector.hpp"

namespace robogame::tool {
namespace {

constexpr const char* kDescription =
    "The nearest-cluster baseline: per scan, the centroid of the nearest segment of at least 3 returns and\n"
    "at most 0.5 m across, 0.3-4 m from the laser, is written as track 1 (t,track_id,x,y,0,0,0, laser\n"
    "frame), the tracks CSV of robogame-tool track; score it with score-tracks. The first bad line ends\n"
    "the run (exit 1); so does a recording without a scan of usable geometry.";

constexpr double kMinRange = 0.3;
constexpr double kMaxRange = 4.0;
constexpr double kMaxWidth = 0.5;

int run_follow_nearest(const std::string& scans_path, const std::string& out_path) {
  recordings::RecordingReader reader;
  std::string error;
  if (!reader.open(scans_path, error)) {
    std::fprintf(stderr, "follow-nearest: %s\n", error.c_str());
    return 1;
  }
  std::FILE* out = std::fopen(out_path.c_str(), "w");
  if (out == nullptr) {
    std::fprintf(stderr, "follow-nearest: cannot write '%s': %s\n", out_path.c_str(), std::strerror(errno));
    return 1;
  }
  std::fprintf(out, "# t,track_id,x,y,vx,vy,heading (laser frame; nearest-cluster baseline)\n");
  auto trig = std::make_unique<core::BeamTrigTable>();
  auto points = std::make_unique<core::FixedVector<perception::ScanPoint, core::kMaxBeams>>();
  auto segments = std::make_unique<core::FixedVector<perception::Segment, perception::kMaxSegments>>();
  auto scan = std::make_unique<recordings::RecordedScan>();
  const perception::SegmentationParams segmentation;
  std::size_t scans = 0;
  std::size_t refused = 0;
  std::size_t with_person = 0;
  while (reader.next(*scan, error)) {
    if (!trig->prepare(scan->scan)) {
      if (refused++ == 0) {
        std::fprintf(stderr, "follow-nearest: %s: line %d: scan at t %s refused: unusable geometry\n",
                     scans_path.c_str(), reader.line_number(), scan->t_text.c_str());
      }
      continue;
    }
    ++scans;
    perception::extract_points(scan->scan, *trig, segmentation, *points);
    (void)perception::segment_points(points->span(), segmentation, *segments);
    double best = kMaxRange;
    core::Vec2 best_at;
    for (const perception::Segment& s : *segments) {
      const auto& p = *points;
      if (s.size() < 3 || core::distance(p[s.first].position, p[s.last].position) > kMaxWidth) {
        continue;
      }
      core::Vec2 sum;
      for (std::size_t i = s.first; i <= s.last; ++i) {
        sum += p[i].position;
      }
      const core::Vec2 centroid = sum / static_cast<double>(s.size());
      const double r = centroid.norm();
      if (r >= kMinRange && r < best) {
        best = r;
        best_at = centroid;
      }
    }
    if (best < kMaxRange) {
      ++with_person;
      std::fprintf(out, "%s,1,%.4f,%.4f,0,0,0\n", scan->t_text.c_str(), best_at.x, best_at.y);
    }
  }
  const bool failed = !error.empty();
  if (failed) {
    std::fprintf(stderr, "follow-nearest: %s\n", error.c_str());
  }
  if (std::fclose(out) != 0) {
    std::fprintf(stderr, "follow-nearest: writing '%s' failed: %s\n", out_path.c_str(), std::strerror(errno));
    return 1;
  }
  std::fprintf(stderr, "follow-nearest: %zu scans (%zu refused), %zu scans with a person\n", scans, refused,
               with_person);
  if (!failed && scans == 0) {
    std::fprintf(stderr, "follow-nearest: %s: no scan of usable geometry\n", scans_path.c_str());
    return 1;
  }
  return failed ? 1 : 0;
}

struct FollowOptions {
  std::string scans_path;
  std::string out_path;
};

CommandRun setup_follow_nearest(CLI::App& command) {
  auto o = std::make_shared<FollowOptions>();
  command.footer(kDescription);
  command.add_option("--scans", o->scans_path, "the recording (laser CSV or BreezySLAM .dat)")
      ->option_text("FILE")
      ->required();
  command.add_option("--out", o->out_path, "the tracks CSV written")->option_text("TRACKS.csv")->required();
  return [o] { return run_follow_nearest(o->scans_path, o->out_path); };
}

const CommandRegistration kRegistration{
    {"follow-nearest", "the nearest-cluster baseline: the nearest person-sized cluster per scan",
     setup_follow_nearest}};

}  // namespace
}  // namespace robogame::tool
