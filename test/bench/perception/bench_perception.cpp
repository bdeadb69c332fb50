// Time per 682-beam URG-04LX scan through the whole tracker (segmentation, legs, assignment, filters,
// static map) with 0, 1 and 5 people walking in a furnished room, without and with the leg classifier
// (BM_TrackerScan/PEOPLE/MODEL/EGO; EGO 1: the laser also drives and turns and its motion is matched from
// the scans, EgoMotion, before each scan is tracked: the time is the sum, match_median_us the matcher's
// share). Reports the median (Google Benchmark's
// aggregate); per scan, the median and worst wall-clock time (median_us, worst_us) and thread CPU time
// (median_cpu_us, worst_cpu_us: what the tracker costs when other processes share the core).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <memory>
#include <vector>

#include "app/leg_model/leg_model_file.hpp"
#include "app/robogame-sim/world/gait.hpp"
#include "app/robogame-sim/world/laser_model.hpp"
#include "app/robogame-sim/world/scene.hpp"
#include "firmware/perception/ego_motion.hpp"
#include "firmware/perception/tracker.hpp"

namespace {

using namespace robogame;

std::vector<core::LaserScan> make_scans(int people, int count, bool moving_laser) {
  sim::LaserParams laser;
  laser.sigma_relative = 0.0;
  laser.dropout = 0.0;
  sim::LaserModel caster(laser, 11);
  std::vector<sim::WalkingPerson> walkers(static_cast<std::size_t>(people));
  std::vector<core::LaserScan> scans(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    const double t = 0.1 * k;
    sim::Scene scene;
    scene.segments.push_back({{-2.0, -4.0}, {6.0, -4.0}});
    scene.segments.push_back({{6.0, -4.0}, {6.0, 4.0}});
    scene.segments.push_back({{6.0, 4.0}, {-2.0, 4.0}});
    for (const core::Vec2 c : {core::Vec2{2.0, 2.5}, core::Vec2{4.0, -2.5}}) {
      for (const core::Vec2 o :
           {core::Vec2{0.2, 0.2}, core::Vec2{-0.2, 0.2}, core::Vec2{0.2, -0.2}, core::Vec2{-0.2, -0.2}}) {
        scene.circles.push_back({c + o, 0.02});
      }
    }
    for (int i = 0; i < people; ++i) {
      const double phase = 0.1 * t + 1.2 * i;
      const core::Vec2 p{1.2 + 0.5 * i + 0.4 * std::sin(phase), -2.5 + 1.2 * i + 1.5 * std::sin(2.0 * phase)};
      walkers[static_cast<std::size_t>(i)].set_state(p, 1.0, 1.0);
      walkers[static_cast<std::size_t>(i)].add_to(scene);
    }
    // A laser that sways and turns back and forth (0.3 m, 0.5 rad), as a robot following someone.
    const core::Pose2 laser_pose =
        moving_laser ? core::Pose2{0.3 * std::sin(0.5 * t), 0.0, 0.5 * std::sin(0.4 * t)} : core::Pose2{};
    caster.scan_from(laser_pose, scene.segments, scene.circles,
                     core::time_from_ns(static_cast<std::int64_t>((1.0 + t) * 1e9)),
                     scans[static_cast<std::size_t>(k)]);
  }
  return scans;
}

// Thread CPU time: unlike the wall clock it does not count the time other processes hold the core.
double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

double median_of(std::vector<double>& v) {
  if (v.empty()) {
    return 0.0;
  }
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

void BM_TrackerScan(benchmark::State& state) {
  const int people = static_cast<int>(state.range(0));
  const bool ego_motion = state.range(2) != 0;
  const auto scans = make_scans(people, 400, ego_motion);
  perception::Params params;
  // Second argument 1: the shipped leg classifier decides which segments are legs (0: the hand-written
  // tests).
  if (state.range(1) != 0) {
    params.leg_model = &leg_model::builtin_leg_model();
  }
  auto tracker = std::make_unique<perception::PersonTracker>(params);
  auto ego = std::make_unique<perception::EgoMotion>(params.ego_motion);
  std::vector<double> match_us;
  match_us.reserve(1'000'000);
  std::size_t k = 0;
  std::int64_t stamp_ns = 1'000'000'000;
  std::size_t tracks = 0;
  std::vector<double> wall_us;
  std::vector<double> cpu_us;
  wall_us.reserve(1'000'000);
  cpu_us.reserve(1'000'000);
  for (auto _ : state) {
    core::LaserScan& scan = const_cast<core::LaserScan&>(scans[k % scans.size()]);
    stamp_ns += 100'000'000;
    scan.stamp = core::time_from_ns(stamp_ns);  // keep time increasing across laps
    const double cpu_start = thread_cpu_us();
    const auto start = std::chrono::steady_clock::now();
    core::Pose2 pose;
    if (ego_motion) {
      pose = ego->advance(scan);
    }
    const auto matched = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(tracker->process(scan, pose));
    if (ego_motion) {
      ego->exclude_tracked(*tracker);
    }
    const auto stop = std::chrono::steady_clock::now();
    const double cpu_stop = thread_cpu_us();
    if (k > 0 && wall_us.size() < wall_us.capacity()) {  // the first scan fills the trigonometry table
      wall_us.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
      cpu_us.push_back(cpu_stop - cpu_start);
      match_us.push_back(std::chrono::duration<double, std::micro>(matched - start).count());
    }
    tracks = std::max(tracks, tracker->track_count());
    ++k;
  }
  const double worst_wall = wall_us.empty() ? 0.0 : *std::max_element(wall_us.begin(), wall_us.end());
  const double worst_cpu = cpu_us.empty() ? 0.0 : *std::max_element(cpu_us.begin(), cpu_us.end());
  state.counters["median_us"] = median_of(wall_us);
  state.counters["worst_us"] = worst_wall;
  state.counters["median_cpu_us"] = median_of(cpu_us);
  state.counters["worst_cpu_us"] = worst_cpu;
  state.counters["max_tracks"] = static_cast<double>(tracks);
  state.counters["match_median_us"] = ego_motion ? median_of(match_us) : 0.0;
}
BENCHMARK(BM_TrackerScan)
    ->ArgsProduct({{0, 1, 5}, {0, 1}, {0}})
    ->Args({0, 1, 1})
    ->Args({1, 1, 1})
    ->Args({5, 1, 1})
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
