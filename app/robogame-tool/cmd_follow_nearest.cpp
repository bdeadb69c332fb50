// robogame-tool follow-nearest: the simplest baseline for the person tracker. Each scan, the nearest
// cluster of returns of person size is "the person" (one track, id 1): no classifier, no filter, no memory.
// Scored like the tracker (score-tracks), it shows what the tracker's machinery adds.

#include <cstdio>
#include <memory>
#include <string>

#include "app/recordings/recordings.hpp"
#include "app/robogame-tool/command.hpp"
#include "firmware/core/beam_trig.hpp"
#include "firmware/perception/leg_detector.hpp"

namespace robogame::tool {
namespace {

constexpr const char* kUsage =
    "usage: robogame-tool follow-nearest --scans FILE --out TRACKS.csv\n"
    "  The nearest-cluster baseline: per scan, the centroid of the nearest segment of at least 3 returns "
    "and\n"
    "  at most 0.5 m across, 0.3-4 m from the laser, is written as track 1 (t,track_id,x,y,0,0,0, laser\n"
    "  frame), the tracks CSV of robogame-tool track; score it with score-tracks.\n";

constexpr double kMinRange = 0.3;
constexpr double kMaxRange = 4.0;
constexpr double kMaxWidth = 0.5;

int run_follow_nearest(std::span<const std::string_view> args) {
  std::string scans_path;
  std::string out_path;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "-h" || args[i] == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (i + 1 >= args.size() || (args[i] != "--scans" && args[i] != "--out")) {
      std::fprintf(stderr, "follow-nearest: unknown option or missing value '%.*s'\n%s",
                   static_cast<int>(args[i].size()), args[i].data(), kUsage);
      return 2;
    }
    (args[i] == "--scans" ? scans_path : out_path) = std::string(args[i + 1]);
    ++i;
  }
  if (scans_path.empty() || out_path.empty()) {
    std::fprintf(stderr, "follow-nearest: --scans and --out are required\n%s", kUsage);
    return 2;
  }
  recordings::RecordingReader reader;
  std::string error;
  if (!reader.open(scans_path, error)) {
    std::fprintf(stderr, "follow-nearest: %s\n", error.c_str());
    return 1;
  }
  std::FILE* out = std::fopen(out_path.c_str(), "w");
  if (out == nullptr) {
    std::fprintf(stderr, "follow-nearest: cannot write '%s'\n", out_path.c_str());
    return 1;
  }
  std::fprintf(out, "# t,track_id,x,y,vx,vy,heading (laser frame; nearest-cluster baseline)\n");
  auto trig = std::make_unique<core::BeamTrigTable>();
  auto points = std::make_unique<core::FixedVector<perception::ScanPoint, core::kMaxBeams>>();
  auto segments = std::make_unique<core::FixedVector<perception::Segment, perception::kMaxSegments>>();
  auto scan = std::make_unique<recordings::RecordedScan>();
  const perception::SegmentationParams segmentation;
  std::size_t scans = 0;
  std::size_t with_person = 0;
  while (reader.next(*scan, error)) {
    ++scans;
    if (!trig->prepare(scan->scan)) {
      continue;
    }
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
    std::fprintf(stderr, "follow-nearest: writing '%s' failed\n", out_path.c_str());
    return 1;
  }
  std::fprintf(stderr, "follow-nearest: %zu scans, %zu scans with a person\n", scans, with_person);
  return failed ? 1 : 0;
}

const CommandRegistration kRegistration{
    {"follow-nearest", "the nearest-cluster baseline: the nearest person-sized cluster per scan",
     run_follow_nearest}};

}  // namespace
}  // namespace robogame::tool
