#include "app/robogame-sim/recorder/recording.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>
#include <vector>

#include "app/robogame-sim/world/laser_model.hpp"

namespace robogame::sim {

namespace {

constexpr int kStepsPerScan = 5;  // the people and the robot move in 20 ms steps between the 100 ms scans

// Whether a point (laser frame) lies within the laser's angles and range. Returns true when it does.
bool in_view(const LaserParams& p, core::Vec2 local) {
  const double r = local.norm();
  const double bearing = local.angle();
  const double angle_max = p.angle_min + (p.steps - 1) * p.angle_increment;
  return r >= p.range_min && r <= p.range_max && bearing >= p.angle_min && bearing <= angle_max;
}

// An open output file, closed when it goes out of scope.
struct OutFile {
  std::FILE* f = nullptr;
  OutFile(const std::filesystem::path& path) : f(std::fopen(path.c_str(), "w")) {}
  OutFile(const OutFile&) = delete;
  OutFile& operator=(const OutFile&) = delete;
  ~OutFile() {
    if (f != nullptr) {
      std::fclose(f);
    }
  }
  // Closes the file. Returns false when anything written to it was lost.
  bool close() {
    const bool ok = f != nullptr && std::ferror(f) == 0 && std::fclose(f) == 0;
    f = nullptr;
    return ok;
  }
};

// How many of the scan's returns lie on one of `legs` (world frame): beams that the scan kept (no dropout,
// in range) whose exact hit (`exact`, the noise-free cast of the same scan) is on a leg's circle.
int returns_on_legs(const core::LaserScan& scan, std::span<const double> exact, const core::Pose2& laser_pose,
                    const std::array<Circle, 2>& legs) {
  constexpr double kOnCircle = 1e-6;  // m: an exact hit lies on the circle up to rounding
  int returns = 0;
  for (std::size_t i = 0; i < scan.count; ++i) {
    if (!scan.valid(i) || !std::isfinite(exact[i])) {
      continue;
    }
    const double bearing =
        laser_pose.heading + scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    const core::Vec2 hit = laser_pose.position + core::Vec2{std::cos(bearing), std::sin(bearing)} * exact[i];
    for (const Circle& leg : legs) {
      if (std::abs((hit - leg.centre).norm() - leg.radius) < kOnCircle) {
        ++returns;
        break;
      }
    }
  }
  return returns;
}

}  // namespace

RecordingSummary run_recording(const RecordingSpec& spec,
                               const std::function<void(const RecordedFrame&)>& on_frame) {
  Rng seeds(spec.seed);
  ScenarioWorld world(spec.scenario, seeds.fork());
  return record_world(world, seeds.fork(), spec.duration_s, on_frame);
}

RecordingSummary record_world(ScenarioWorld& world, std::uint64_t laser_seed, double duration_s,
                              const std::function<void(const RecordedFrame&)>& on_frame) {
  const LaserParams params;
  LaserModel laser(params, laser_seed);
  auto scan = std::make_unique<core::LaserScan>();
  const core::Pose2 first_laser = world.robot().compose(params.mount);
  const auto scans = static_cast<std::size_t>(std::llround(duration_s / params.period_s));
  std::vector<Circle> circles;
  std::vector<BodyTruth> bodies;
  std::vector<LabelRow> labels;
  std::vector<double> exact(params.steps);
  std::set<int> ids;
  RecordingSummary summary;
  for (std::size_t k = 0; k < scans; ++k) {
    const double t = static_cast<double>(k) * params.period_s;
    circles.assign(world.scene().circles.begin(), world.scene().circles.end());
    world.append_legs(circles);
    laser.scan(world.robot(), world.scene().segments, circles,
               core::time_from_ns(static_cast<std::int64_t>(k) * 100'000'000), *scan);
    const core::Pose2 laser_pose = world.robot().compose(params.mount);
    bodies.clear();
    world.append_bodies(bodies);
    labels.clear();
    laser.cast(laser_pose, world.scene().segments, circles, exact);
    for (const BodyTruth& b : bodies) {
      const core::Vec2 local = laser_pose.inverse_transform(b.position);
      if (in_view(params, local)) {
        labels.push_back({b.id, local, returns_on_legs(*scan, exact, laser_pose, b.legs)});
        ids.insert(b.id);
      }
    }
    on_frame(RecordedFrame{t, *scan, first_laser.relative(laser_pose), labels});
    ++summary.scans;
    summary.labels += labels.size();
    for (int s = 0; s < kStepsPerScan; ++s) {
      world.step(params.period_s / kStepsPerScan);
    }
  }
  summary.people = ids.size();
  return summary;
}

bool write_recording(const RecordingSpec& spec, const std::string& dir, RecordingSummary& summary,
                     std::string& error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const std::filesystem::path base(dir);
  OutFile scans(base / "scans.csv");
  OutFile gt(base / "gt.csv");
  std::unique_ptr<OutFile> odometry;
  if (scenario_info(spec.scenario).odometry) {
    odometry = std::make_unique<OutFile>(base / "odometry.csv");
  }
  for (const auto& [file, name] :
       {std::pair{&scans, "scans.csv"}, {&gt, "gt.csv"}, {odometry.get(), "odometry.csv"}}) {
    if (file != nullptr && file->f == nullptr) {
      error = "cannot write '" + (base / name).string() + "'";
      return false;
    }
  }
  std::fprintf(scans.f,
               "# t,t_header,frame,angle_min,angle_increment,range_min,range_max,n,ranges... "
               "(robogame-sim record --scenario %s --seed %llu)\n",
               std::string(scenario_name(spec.scenario)).c_str(), static_cast<unsigned long long>(spec.seed));
  std::fprintf(gt.f,
               "# t,id,x,y,returns (body centre, laser frame; the scan's returns on the person's legs)\n");
  if (odometry) {
    std::fprintf(odometry->f, "# t,x,y,heading (the laser's pose in the frame of its first pose)\n");
  }
  summary = run_recording(spec, [&](const RecordedFrame& frame) {
    char t_text[32];
    std::snprintf(t_text, sizeof t_text, "%.3f", frame.t);
    const core::LaserScan& s = frame.scan;
    std::fprintf(scans.f, "%s,%s,laser,%.9f,%.9f,%.3f,%.3f,%u", t_text, t_text, s.angle_min,
                 s.angle_increment, static_cast<double>(s.range_min), static_cast<double>(s.range_max),
                 static_cast<unsigned>(s.count));
    for (std::size_t i = 0; i < s.count; ++i) {
      if (s.valid(i)) {
        std::fprintf(scans.f, ",%.3f", static_cast<double>(s.ranges[i]));
      } else {
        std::fputs(",inf", scans.f);
      }
    }
    std::fputc('\n', scans.f);
    for (const LabelRow& l : frame.labels) {
      std::fprintf(gt.f, "%s,%d,%.4f,%.4f,%d\n", t_text, l.id, l.position.x, l.position.y, l.returns);
    }
    if (odometry) {
      std::fprintf(odometry->f, "%s,%.5f,%.5f,%.6f\n", t_text, frame.odometry.position.x,
                   frame.odometry.position.y, frame.odometry.heading);
    }
  });
  for (const auto& [file, name] :
       {std::pair{&scans, "scans.csv"}, {&gt, "gt.csv"}, {odometry.get(), "odometry.csv"}}) {
    if (file != nullptr && !file->close()) {
      error = "writing '" + (base / name).string() + "' failed";
      return false;
    }
  }
  return true;
}

int run_record(const std::string& out_dir, const std::string& scenario, std::uint64_t seed,
               double duration_s) {
  const std::optional<ScenarioKind> kind = scenario_from_name(scenario);
  if (!kind) {
    std::fprintf(stderr, "robogame-sim: record: unknown scenario '%s' (%s)\n", scenario.c_str(),
                 scenario_names().c_str());
    return 2;
  }
  if (!(duration_s > 0.0) || duration_s > 3600.0) {
    std::fprintf(stderr, "robogame-sim: record: --duration must be in (0, 3600] seconds\n");
    return 2;
  }
  RecordingSummary summary;
  std::string error;
  if (!write_recording({*kind, seed, duration_s}, out_dir, summary, error)) {
    std::fprintf(stderr, "robogame-sim: record: %s\n", error.c_str());
    return 1;
  }
  std::printf("record: %s seed %llu: %zu scans, %zu labels, %zu people -> %s\n", scenario.c_str(),
              static_cast<unsigned long long>(seed), summary.scans, summary.labels, summary.people,
              out_dir.c_str());
  return 0;
}

}  // namespace robogame::sim
