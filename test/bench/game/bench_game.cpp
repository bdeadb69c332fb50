// Benchmarks of the game core:
//  - case retrieval against the number of cases (1 000 / 10 000 / 100 000), same storage for all sizes;
//  - Controller::step per tick (median, p99, worst) with 10 000 and 100 000 cases, in a simulated game
//    with the person tracker running on synthetic scans (perception included), or with the person
//    injected (the whole game exercised). Wall time and this thread's CPU time per tick are both kept:
//    on a shared machine the wall time's tail is mostly the process being preempted;
//  - Roamer::step in a tight pocket (the two-degree search) and in the open.
// Run: build/release/test/bench/game/bench_game (see docs/game.md for recorded numbers).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <memory>
#include <random>
#include <vector>

#include "firmware/cbr/case_base.hpp"
#include "firmware/controller/controller.hpp"
#include "firmware/core/angles.hpp"
#include "firmware/motion/kinematics.hpp"
#include "firmware/motion/roam.hpp"
#include "firmware/perception/tracker.hpp"

namespace {

using namespace robogame;

constexpr std::size_t kBigCapacity = 120000;
using BigBase = cbr::CaseBaseStorage<kBigCapacity>;

// Fills a base with n cases for n / 1000 players (at least one) spread over 8 m x 8 m and all headings,
// as loaded from the store (uniform, not packed: a harder case for the index than grown cases).
void fill(cbr::CaseBase& base, std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> pos(-4.0F, 4.0F);
  std::uniform_real_distribution<float> ang(-3.14159F, 3.14159F);
  const auto players = static_cast<std::uint32_t>(std::max<std::size_t>(1, n / 1000));
  for (std::size_t i = 0; i < n; ++i) {
    cbr::Case c;
    c.id = static_cast<cbr::CaseId>(i + 1);
    c.player = 1 + static_cast<cbr::PlayerId>(i % players);
    c.x = pos(rng);
    c.y = pos(rng);
    c.heading = ang(rng);
    c.psi = 0.5F;
    (void)base.load(c);
  }
}

BigBase& shared_base() {
  static auto* base = new BigBase();  // 7 MB: once, never freed (benchmark process)
  return *base;
}

void BM_Retrieval(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  BigBase& base = shared_base();
  base.clear();
  base.mark_all_exported();
  fill(base, n, 7);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> pos(-4.0F, 4.0F);
  std::uniform_real_distribution<float> ang(-3.14159F, 3.14159F);
  const auto players = static_cast<std::uint32_t>(std::max<std::size_t>(1, n / 1000));
  std::vector<cbr::Observation> queries(4096);
  for (cbr::Observation& q : queries) {
    q = {1 + static_cast<cbr::PlayerId>(rng() % players), pos(rng), pos(rng), ang(rng)};
  }
  std::size_t i = 0;
  std::size_t hits = 0;
  for (auto _ : state) {
    const cbr::Case* c = base.nearest(queries[i++ & 4095U]);
    hits += c != nullptr ? 1 : 0;
    benchmark::DoNotOptimize(c);
  }
  state.counters["cases"] = static_cast<double>(base.size());
  state.counters["hit_rate"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_Retrieval)->Arg(1000)->Arg(10000)->Arg(100000);

// The access pattern of the game: one player walking, so consecutive ticks query neighbouring places.
void BM_RetrievalTrajectory(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  BigBase& base = shared_base();
  base.clear();
  base.mark_all_exported();
  fill(base, n, 7);
  const auto players = static_cast<std::uint32_t>(std::max<std::size_t>(1, n / 1000));
  double t = 0.0;
  std::size_t hits = 0;
  std::uint32_t player = 1;
  for (auto _ : state) {
    // 50 Hz ticks of a person walking a 3 m figure; a new player every 20 s of walking.
    t += 0.02;
    if (t > 20.0) {
      t = 0.0;
      player = 1 + (player % players);
    }
    const cbr::Observation q{player, static_cast<float>(3.0 * std::sin(0.3 * t)),
                             static_cast<float>(2.0 * std::sin(0.47 * t)),
                             static_cast<float>(std::sin(0.2 * t) * 3.0)};
    const cbr::Case* c = base.nearest(q);
    hits += c != nullptr ? 1 : 0;
    benchmark::DoNotOptimize(c);
  }
  state.counters["cases"] = static_cast<double>(base.size());
  state.counters["hit_rate"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_RetrievalTrajectory)->Arg(1000)->Arg(10000)->Arg(100000);

// CPU time of this thread in microseconds: unlike wall time it does not count the time the process
// waits while another one runs on a shared machine (one system call per reading: ~1 us resolution).
double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

// The q-quantile (0..1) of the samples (sorts them). Returns 0 for no samples.
double percentile(std::vector<double>& v, double q) {
  if (v.empty()) {
    return 0.0;
  }
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

// A round room of radius 4 m around the robot's start and a person's two legs, seen from the robot.
void make_scan(core::LaserScan& s, core::TimePoint stamp, const core::Pose2& robot, core::Vec2 person,
               double person_heading) {
  s.stamp = stamp;
  s.angle_min = -2.08621;
  s.angle_increment = 0.00613592;
  s.count = 682;
  const core::Vec2 side = core::unit_vector(person_heading + core::kPi / 2) * 0.12;
  const core::Vec2 legs[2] = {robot.inverse_transform(person + side), robot.inverse_transform(person - side)};
  for (std::size_t i = 0; i < s.count; ++i) {
    const core::Vec2 d = core::unit_vector(s.angle_of(i));
    // Wall of the room: solve |robot + t d_world| = 4.
    const core::Vec2 dw = core::rotate(d, robot.heading);
    const double b = robot.position.dot(dw);
    const double c = robot.position.squared_norm() - 16.0;
    double r = -b + std::sqrt(std::max(0.0, b * b - c));
    for (const core::Vec2 leg : legs) {
      const double along = d.dot(leg);
      const double across2 = leg.squared_norm() - along * along;
      if (along > 0.0 && across2 < 0.0036) {
        r = std::min(r, along - std::sqrt(0.0036 - across2));
      }
    }
    s.ranges[i] = static_cast<float>(std::min(r, 5.5));
  }
}

// A simulated game: the person walks a slow figure in front of the robot's start; the ball is picked up
// 2 s into each approach and returned 25 s into Evaluate (one Negative period, then Positive).
void run_game(benchmark::State& state, cbr::CaseBase& base, bool inject_person) {
  controller::ControllerParams params;
  params.game.rest_after_game_s = 2.0;
  controller::Controller ctl(params, base);
  controller::Outputs out;
  core::LaserScan scan;
  core::TimePoint now = core::time_from_ns(1'000'000'000);
  core::Pose2 robot;
  const double dt = 0.02;
  double t = 0.0;
  bool ball = true;
  core::TimePoint state_since = now;
  game::State last_state = game::State::kRoam;
  std::vector<double> tick_us;
  std::vector<double> tick_cpu_us;
  std::vector<double> scan_tick_us;
  tick_us.reserve(1 << 20);
  tick_cpu_us.reserve(1 << 20);
  scan_tick_us.reserve(1 << 18);
  std::uint64_t evaluate_ticks = 0;
  perception::PersonEstimate est;
  for (auto _ : state) {
    const core::Vec2 person{2.0 + 0.8 * std::sin(0.3 * t), 1.0 * std::sin(0.21 * t)};
    const core::Vec2 vel{0.24 * std::cos(0.3 * t), 0.21 * std::cos(0.21 * t)};
    const double heading = std::atan2(vel.y, vel.x);
    controller::Inputs in;
    in.now = now;
    in.laser = {true, now};
    in.drives = {true, now};
    in.cup = {true, now};
    in.odometry = robot;
    in.ball_in_cup = ball;
    in.player_id = 1;
    const long tick = std::lround(t / dt);
    if (tick % 5 == 0) {
      make_scan(scan, now, robot, person, heading);
      in.new_scan = &scan;
    }
    if (inject_person) {
      est.track_id = 1;
      est.position = person;
      est.velocity = vel;
      est.heading = heading;
      est.stamp = now;
      in.person = &est;
    }
    const double cpu0 = thread_cpu_us();
    const auto t0 = std::chrono::steady_clock::now();
    ctl.step(in, out);
    const auto t1 = std::chrono::steady_clock::now();
    const double cpu1 = thread_cpu_us();
    const double us = std::chrono::duration<double, std::micro>(t1 - t0).count();
    state.SetIterationTime(us * 1e-6);
    tick_us.push_back(us);
    tick_cpu_us.push_back(cpu1 - cpu0);
    if (in.new_scan != nullptr) {
      scan_tick_us.push_back(us);
    }

    // The world moves on.
    if (out.telemetry.state != last_state) {
      last_state = out.telemetry.state;
      state_since = now;
    }
    const double in_state = core::to_seconds(now - state_since);
    if (last_state == game::State::kApproach && in_state > 2.0) {
      ball = false;
    }
    if (last_state == game::State::kEvaluate) {
      ++evaluate_ticks;
      if (in_state > 25.0) {
        ball = true;
      }
    }
    if (last_state == game::State::kRoam) {
      ball = true;
    }
    robot = motion::integrate(robot, out.command, dt);
    now += core::from_seconds(dt);
    t += dt;
  }
  state.counters["median_us"] = percentile(tick_us, 0.5);
  state.counters["p99_us"] = percentile(tick_us, 0.99);
  state.counters["max_us"] = percentile(tick_us, 1.0);
  state.counters["cpu_median_us"] = percentile(tick_cpu_us, 0.5);
  state.counters["cpu_p99_us"] = percentile(tick_cpu_us, 0.99);
  state.counters["scan_median_us"] = percentile(scan_tick_us, 0.5);
  state.counters["cases"] = static_cast<double>(base.size());
  state.counters["games"] = static_cast<double>(ctl.game().counters().games_started);
  state.counters["evaluate_frac"] = static_cast<double>(evaluate_ticks) / static_cast<double>(tick_us.size());
  state.counters["tracks_confirmed"] = static_cast<double>(ctl.tracker().counters().confirmations);
}

void BM_ControllerStep(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const bool inject = state.range(1) != 0;
  BigBase& base = shared_base();
  base.clear();
  base.mark_all_exported();
  fill(base, n, 3);
  run_game(state, base, inject);
}
// Args: cases preloaded, person injected (0 = from the tracker on the scans). 50 000 ticks = 1000 s.
BENCHMARK(BM_ControllerStep)
    ->Args({10000, 0})
    ->Args({100000, 0})
    ->Args({10000, 1})
    ->Args({100000, 1})
    ->UseManualTime()
    ->Iterations(50000)
    ->Unit(benchmark::kMicrosecond);

// Roamer::step with 2 001 obstacle points (about a scan plus a full blind memory), robot frame. Pocket: the
// robot in a room's corner with a table leg inside its margin, where the coarse candidates are all blocked
// and the two-degree search runs (the worst case of a tick's roaming); open: the same walls 2 m away.
void BM_RoamStep(benchmark::State& state) {
  const bool pocket = state.range(0) != 0;
  const double gap_x = pocket ? 0.38 : 2.0;
  const double gap_y = pocket ? 0.34 : 2.0;
  const core::Pose2 pose{{0.0, 0.0}, -2.9};
  std::vector<core::Vec2> points;
  for (int i = 0; i < 1000; ++i) {
    const double along = -4.0 + 0.005 * i;
    points.push_back(pose.inverse_transform({along, -gap_y}));  // the wall below
    points.push_back(pose.inverse_transform({gap_x, along}));   // the wall to the right
  }
  points.push_back(pose.inverse_transform({-0.02, 0.26}));  // the table leg, 0.26 m away
  const double swept = 0.23 + 0.05;
  const motion::RoamParams params;
  bool escaped = false;
  for (auto _ : state) {
    motion::Roamer roamer(params);  // fresh each time: the choice is made on the first step
    const core::Twist2 t = roamer.step(pose, points, swept, core::time_from_ns(0));
    escaped = std::abs(core::angle_difference(roamer.target_heading(), pose.heading)) < 1.0;
    benchmark::DoNotOptimize(t);
  }
  state.counters["points"] = static_cast<double>(points.size());
  state.counters["way_out_ahead"] = escaped ? 1.0 : 0.0;
}
BENCHMARK(BM_RoamStep)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
