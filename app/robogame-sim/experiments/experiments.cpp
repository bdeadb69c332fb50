#include "app/robogame-sim/experiments/experiments.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "app/game_store/game_recorder.hpp"
#include "app/robogame-sim/experiments/game_probe.hpp"
#include "app/robogame-sim/experiments/output.hpp"
#include "app/robogame-sim/experiments/session.hpp"
#include "app/robogame-sim/sim/scene.hpp"
#include "firmware/cbr/case_base.hpp"
#include "hal/clock/wall_clock.hpp"
#ifdef ROBOGAME_SIM_HAVE_FIELD
#include "firmware/field/potential_field.hpp"
#endif

namespace robogame::sim {
namespace {

using CaseStore = cbr::DefaultCaseBase;

// Experiment sizes at --scale 1; a reduced run multiplies them (at least 1 game).
constexpr int kTrainGames = 40;
constexpr int kAdaptGames = 40;
constexpr int kScheduleGames = 50;  // section 4.4: 10 + 40
// Runs per learning rate: one closed-loop run orders neighbouring rates by chance (docs/experiments.md).
constexpr int kLearningRateSeeds = 5;
// train: bases per player, seeds seed .. seed + 9. One 40-game base spreads by about 0.1 in mean PSI from
// seed to seed; over ten the mean moves by about 0.03, below the 0.05 the presets are calibrated to.
constexpr int kTrainSeeds = 10;
constexpr double kMaxSessionS = 4.0 * 3600.0;
// An unusable --scene file is a usage error, as a bad option or --config is in main().
constexpr int kExitBadInput = 2;

int scaled(const Options& o, int games) {
  return std::max(1, static_cast<int>(std::lround(games * o.scale)));
}

bool load_scene(const Options& o, Scene& scene) {
  if (o.scene.empty()) {
    scene = default_scene();
    return true;
  }
  const SceneLoadResult r = load_scene_file(o.scene);
  for (const std::string& e : r.errors) {
    std::fprintf(stderr, "robogame-sim: %s\n", e.c_str());
  }
  if (!r.ok()) {
    return false;
  }
  scene = r.scene;
  return true;
}

WorldParams world_params(const SimGameSettings& g) {
  WorldParams w;
  w.evaluation_period_s = evaluation_period_s(g);
  w.avoid_s = avoid_s(g);
  return w;
}

bool prepare_out(const Options& o) {
  std::string error;
  if (!make_folder(o.out, error)) {
    std::fprintf(stderr, "robogame-sim: %s\n", error.c_str());
    return false;
  }
  return true;
}

bool write(const std::string& path, const std::string& text) {
  std::string error;
  if (!write_file(path, text, error)) {
    std::fprintf(stderr, "robogame-sim: %s\n", error.c_str());
    return false;
  }
  return true;
}

void figures(const Options& o, const std::string& script) {
  if (o.no_figures) {
    return;
  }
  std::string error;
  if (!draw_figures(script, o.out, error)) {
    std::fprintf(stderr, "robogame-sim: %s (the data files are written)\n", error.c_str());
  }
}

// Sample standard deviation. Returns 0 for fewer than two values.
double sample_stddev(const std::vector<double>& v) {
  if (v.size() < 2) {
    return 0.0;
  }
  double mean = 0.0;
  for (const double x : v)
    mean += x;
  mean /= static_cast<double>(v.size());
  double ss = 0.0;
  for (const double x : v)
    ss += (x - mean) * (x - mean);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

double psi_sigma(const cbr::CaseBase& cases) {
  const std::size_t n = cases.size();
  if (n < 2) {
    return 0.0;
  }
  double mean = 0.0;
  for (const cbr::Case& c : cases.cases())
    mean += c.psi;
  mean /= static_cast<double>(n);
  double ss = 0.0;
  for (const cbr::Case& c : cases.cases())
    ss += (c.psi - mean) * (c.psi - mean);
  return std::sqrt(ss / static_cast<double>(n - 1));
}

// Cases as CSV, in the order given.
std::string cases_csv_of(const std::vector<cbr::Case>& sorted) {
  std::ostringstream s;
  s << "id,x,y,heading,psi,visits\n";
  for (const cbr::Case& c : sorted) {
    s << c.id << ',' << fmt_num(c.x) << ',' << fmt_num(c.y) << ',' << fmt_num(c.heading) << ','
      << fmt_num(c.psi) << ',' << c.visits << '\n';
  }
  return s.str();
}

// Cases in id order (the order they were first observed), as CSV.
std::string cases_csv(const cbr::CaseBase& cases) {
  std::vector<cbr::Case> sorted(cases.cases().begin(), cases.cases().end());
  std::sort(sorted.begin(), sorted.end(), [](const cbr::Case& a, const cbr::Case& b) { return a.id < b.id; });
  return cases_csv_of(sorted);
}

// Mean PSI of the base after every lookup (figure 8), and of the looking-up person's own cases.
struct MeanPsiTrace {
  struct Sample {
    std::uint64_t lookup;
    double mean_psi;         // every case of the base
    double person_mean_psi;  // the cases of the person playing
  };
  std::uint64_t last_lookups = 0;
  std::uint64_t index = 0;
  std::vector<Sample> samples;
  void tick(const GameSnapshot& g, cbr::PlayerId person) {
    if (g.cases == nullptr || g.lookups == last_lookups) {
      return;
    }
    index += g.lookups - last_lookups;
    last_lookups = g.lookups;
    samples.push_back(Sample{index, g.cases->mean_psi(), mean_psi_of(*g.cases, person)});
  }
};

// PSI as observed at each lookup (the paper's figure 11 quantity): one row whenever the looked-up case or
// its PSI changes (a person standing in one case gives the same value on every tick of the period).
struct LookupHistory {
  std::uint64_t last_lookups = 0;
  cbr::CaseId last_case = 0;
  double last_psi = -1.0;
  std::ostringstream csv;
  LookupHistory() { csv << "lookup,case,psi\n"; }
  void tick(const GameSnapshot& g) {
    if (g.cases == nullptr || g.lookups == last_lookups) {
      return;
    }
    last_lookups = g.lookups;
    if (g.case_id == last_case && g.psi == last_psi) {
      return;
    }
    last_case = g.case_id;
    last_psi = g.psi;
    csv << g.lookups << ',' << g.case_id << ',' << fmt_num(g.psi) << '\n';
  }
};

void print_progress(const Options& o, const std::string& label, int games, double& next, const TickView& v) {
  if (o.quiet || v.world.time_s() < next) {
    return;
  }
  next += 600.0;
  std::fprintf(stderr, "  %s: %d/%d games, %.0f simulated min\n", label.c_str(), v.games_done, games,
               v.world.time_s() / 60.0);
}

// train_case_base with progress lines and a warning when the session was cut short.
TrainResult play_on(const Options& o, const Scene& scene, PlayerPreset preset, int games, std::uint64_t seed,
                    cbr::CaseBase& cases, int learning_rate, MeanPsiTrace* trace, const std::string& label,
                    cbr::PlayerId player_id = 1, LookupHistory* history = nullptr) {
  double next = 600.0;
  const TrainResult r = train_case_base(
      scene, preset, games, seed, learning_rate, cases,
      [&](const TickView& v) {
        print_progress(o, label, games, next, v);
        if (trace != nullptr)
          trace->tick(v.game, player_id);
        if (history != nullptr)
          history->tick(v.game);
      },
      o.controller, player_id, o.player_parts);
  if (r.session.cut_short) {
    std::fprintf(stderr, "robogame-sim: %s: only %d of %d games were completed in %.0f simulated minutes\n",
                 label.c_str(), r.session.games_done, games, kMaxSessionS / 60.0);
  }
  return r;
}

void print_speed(const SessionResult& r) {
  std::printf(
      "speed: %.0f simulated s in %.2f s of CPU time (%.2f s wall): %.0fx real time on one core "
      "(%llu ticks, %llu scans)\n",
      r.sim_s, r.cpu_s, r.wall_s, r.speed_factor, static_cast<unsigned long long>(r.ticks),
      static_cast<unsigned long long>(r.scans));
}

// Evaluation periods the controller ended over a session (a given-up game's last period is not one).
long long periods_played(const SessionResult& r) {
  long long n = 0;
  for (const ControllerGame& g : r.controller_games) {
    const long long periods = g.periods;
    n += g.result == game::Result::kAbandoned ? std::max(0LL, periods - 1) : periods;
  }
  return n;
}

}  // namespace

double stddev_psi(const cbr::CaseBase& cases) {
  return psi_sigma(cases);
}

double mean_psi_of(const cbr::CaseBase& cases, cbr::PlayerId player) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const cbr::Case& c : cases.cases()) {
    if (c.player == player) {
      sum += c.psi;
      ++n;
    }
  }
  return n > 0 ? sum / static_cast<double>(n) : 0.5;
}

std::vector<cbr::Case> cases_of(const cbr::CaseBase& cases, cbr::PlayerId player) {
  std::vector<cbr::Case> out;
  for (const cbr::Case& c : cases.cases()) {
    if (c.player == player) {
      out.push_back(c);
    }
  }
  std::sort(out.begin(), out.end(), [](const cbr::Case& a, const cbr::Case& b) { return a.id < b.id; });
  return out;
}

TrainResult train_case_base(const Scene& scene, PlayerPreset preset, int games, std::uint64_t seed,
                            int learning_rate, cbr::CaseBase& cases,
                            const std::function<void(const TickView&)>& on_tick,
                            const controller::ControllerParams& base, cbr::PlayerId player_id,
                            const std::optional<SkillParts>& parts) {
  SimGameSettings g;
  g.base = base;
  g.learning_rate = learning_rate;
  g.seed = seed;
  g.player = player_id;
  auto ctrl = make_controller(g, cases);
  SessionPlan plan;
  plan.preset = preset;
  plan.games = games;
  plan.seed = seed;
  plan.player_id = player_id;
  plan.max_sim_s = kMaxSessionS;
  if (parts) {
    plan.parts_of_game = [fixed = *parts](int) { return fixed; };
  }
  Session session(scene, world_params(g), plan, *ctrl);
  TrainResult r;
  r.session = session.run(on_tick);
  r.mean_psi = cases.mean_psi();
  r.cases = cases.size();
  r.sigma = psi_sigma(cases);
  return r;
}

int run_train(const Options& o) {
  const PlayerPreset preset = o.player.value_or(PlayerPreset::kUnskilled);
  if (!o.player_parts && preset != PlayerPreset::kUnskilled && preset != PlayerPreset::kSkilled) {
    std::fprintf(
        stderr, "robogame-sim: train: --player must be unskilled or skilled (or a table of --player-file)\n");
    return 2;
  }
  Scene scene;
  if (!load_scene(o, scene)) {
    return kExitBadInput;
  }
  if (!prepare_out(o)) {
    return 1;
  }
  const int games = o.games.value_or(scaled(o, kTrainGames));
  const int seeds = o.seeds.value_or(kTrainSeeds);
  const std::string name = o.player_parts ? o.player_name : std::string(preset_name(preset));
  std::printf("robogame-sim train: seeds %llu..%llu, player %s, %d games, L = %d, scene %s\n",
              static_cast<unsigned long long>(o.seed), static_cast<unsigned long long>(o.seed + seeds - 1),
              name.c_str(), games, o.learning_rate, scene.name.c_str());
  // The paper's mean PSI for its two players; a player of --player-file has none.
  const bool has_paper = !o.player_parts;
  const double paper = preset == PlayerPreset::kUnskilled ? 0.25 : 0.74;
  // The first seed's base is the one drawn (figure 6); the means over every seed's base say what the
  // player trains, since one closed-loop run of 40 games spreads by about 0.1 from seed to seed.
  TrainResult first;
  double mean_sum = 0.0;
  double mean_min = 1.0;
  double mean_max = 0.0;
  std::ostringstream runs_csv;
  runs_csv << "seed,mean_psi,cases,sigma,games,games_positive,periods\n";
  for (int k = 0; k < seeds; ++k) {
    const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(k);
    auto cases = std::make_unique<CaseStore>(o.controller.cbr);
    const TrainResult r = play_on(o, scene, preset, games, seed, *cases, o.learning_rate, nullptr,
                                  "train " + name + ", seed " + std::to_string(seed));
    runs_csv << seed << ',' << fmt_num(r.mean_psi) << ',' << r.cases << ',' << fmt_num(r.sigma) << ','
             << r.session.games_done << ',' << r.session.games_positive << ',' << periods_played(r.session)
             << '\n';
    std::printf("train %s, seed %llu: mean PSI %.3f over %zu cases\n", name.c_str(),
                static_cast<unsigned long long>(seed), r.mean_psi, r.cases);
    mean_sum += r.mean_psi;
    mean_min = std::min(mean_min, r.mean_psi);
    mean_max = std::max(mean_max, r.mean_psi);
    if (k == 0) {
      first = r;
      if (!write(o.out + "/train_" + name + "_cases.csv", cases_csv(*cases)))
        return 1;
    }
  }
  const TrainResult& r = first;
  const double mean_runs = mean_sum / seeds;
  json::Object j;
  j["player"] = name;
  j["seed"] = o.seed;
  j["games"] = r.session.games_done;
  j["learning_rate"] = o.learning_rate;
  j["mean_psi"] = r.mean_psi;
  j["cases"] = r.cases;
  j["sigma"] = r.sigma;
  j["games_positive"] = r.session.games_positive;
  j["periods"] = periods_played(r.session);
  j["runs"] = seeds;
  j["mean_psi_runs"] = mean_runs;
  j["mean_psi_min"] = mean_min;
  j["mean_psi_max"] = mean_max;
  if (has_paper) {
    j["paper_mean_psi"] = paper;
  }
  j["simulated_s"] = r.session.sim_s;
  j["speed_factor"] = r.session.speed_factor;
  if (!write(o.out + "/train_" + name + ".json", json_file_text(j)) ||
      !write(o.out + "/train_" + name + "_runs.csv", runs_csv.str())) {
    return 1;
  }
  const std::string paper_text = has_paper ? "; paper: " + fmt_num(paper) : std::string();
  std::printf("train %s: mean PSI %.3f over %zu cases (seed %llu), %.3f over %d seeds (%.3f .. %.3f%s)\n",
              name.c_str(), r.mean_psi, r.cases, static_cast<unsigned long long>(o.seed), mean_runs, seeds,
              mean_min, mean_max, paper_text.c_str());
  print_speed(r.session);
  figures(o, "plot_cases.py");
  std::printf("data and figures in %s\n", o.out.c_str());
  return 0;
}

int run_adapt(const Options& o) {
  Scene scene;
  if (!load_scene(o, scene)) {
    return kExitBadInput;
  }
  if (!prepare_out(o)) {
    return 1;
  }
  const int games = o.games.value_or(scaled(o, kAdaptGames));
  std::printf("robogame-sim adapt: seed %llu, %d games per phase, L = %d\n",
              static_cast<unsigned long long>(o.seed), games, o.learning_rate);
  std::ostringstream trace_csv;
  trace_csv << "run,lookup,phase,mean_psi,person_mean_psi\n";
  json::Object j;
  j["seed"] = o.seed;
  j["games_per_phase"] = games;
  struct Run {
    const char* name;
    PlayerPreset first;
    PlayerPreset second;
  };
  constexpr cbr::PlayerId kFirst = 1;
  constexpr cbr::PlayerId kSecond = 2;
  for (const Run run : {Run{"unskilled_then_skilled", PlayerPreset::kUnskilled, PlayerPreset::kSkilled},
                        Run{"skilled_then_unskilled", PlayerPreset::kSkilled, PlayerPreset::kUnskilled}}) {
    auto cases = std::make_unique<CaseStore>(o.controller.cbr);
    MeanPsiTrace trace;
    const TrainResult a = play_on(o, scene, run.first, games, o.seed, *cases, o.learning_rate, &trace,
                                  std::string(run.name) + " (training)", kFirst);
    const std::size_t phase1 = trace.samples.size();
    if (!write(o.out + "/adapt_" + run.name + "_before_cases.csv", cases_csv(*cases)))
      return 1;
    // The same base twice: the second player filed under the first one's id (the paper's figure 8: one
    // case base that adapts), and under an id of their own (retrieval by person id: their own cases).
    auto own = std::make_unique<CaseStore>(o.controller.cbr);
    copy_cases(*cases, *own);
    const std::vector<cbr::Case> first_before = cases_of(*own, kFirst);
    MeanPsiTrace own_trace;
    own_trace.samples = trace.samples;
    own_trace.index = trace.index;
    const TrainResult b = play_on(o, scene, run.second, games, o.seed + 1000, *cases, o.learning_rate, &trace,
                                  std::string(run.name) + " (new player, same id)", kFirst);
    const TrainResult c = play_on(o, scene, run.second, games, o.seed + 1000, *own, o.learning_rate,
                                  &own_trace, std::string(run.name) + " (new player, own id)", kSecond);
    const std::vector<cbr::Case> first_after = cases_of(*own, kFirst);
    const bool untouched = first_before.size() == first_after.size() &&
                           std::equal(first_before.begin(), first_before.end(), first_after.begin(),
                                      [](const cbr::Case& x, const cbr::Case& y) {
                                        return x.id == y.id && x.psi == y.psi && x.visits == y.visits;
                                      });
    const std::string own_name = std::string(run.name) + "_two_ids";
    for (const auto& [name, samples] :
         {std::pair{std::string(run.name), &trace.samples}, std::pair{own_name, &own_trace.samples}}) {
      for (std::size_t i = 0; i < samples->size(); ++i) {
        const MeanPsiTrace::Sample& t = (*samples)[i];
        trace_csv << name << ',' << t.lookup << ',' << (i < phase1 ? 1 : 2) << ',' << fmt_num(t.mean_psi)
                  << ',' << fmt_num(t.person_mean_psi) << '\n';
      }
    }
    if (!write(o.out + "/adapt_" + run.name + "_after_cases.csv", cases_csv(*cases)) ||
        !write(o.out + "/adapt_" + own_name + "_before_cases.csv", cases_csv_of(first_before)) ||
        !write(o.out + "/adapt_" + own_name + "_after_cases.csv", cases_csv_of(cases_of(*own, kSecond))))
      return 1;
    j[std::string(run.name) + "_mean_psi_before"] = a.mean_psi;
    j[std::string(run.name) + "_mean_psi_after"] = b.mean_psi;
    j[std::string(run.name) + "_cases_after"] = b.cases;
    j[own_name + "_second_person_mean_psi"] = mean_psi_of(*own, kSecond);
    j[own_name + "_second_person_cases"] = cases_of(*own, kSecond).size();
    j[own_name + "_first_person_untouched"] = untouched;
    std::printf("%s: mean PSI %.3f after training, %.3f after the other player (%zu cases)\n", run.name,
                a.mean_psi, b.mean_psi, b.cases);
    std::printf(
        "%s: with an id of their own the second person's %zu cases average %.3f; the first person's "
        "%zu cases %s\n",
        own_name.c_str(), cases_of(*own, kSecond).size(), mean_psi_of(*own, kSecond), first_after.size(),
        untouched ? "are untouched" : "CHANGED");
    print_speed(b.session);
    print_speed(c.session);
  }
  if (!write(o.out + "/adapt_mean_psi.csv", trace_csv.str()) ||
      !write(o.out + "/adapt.json", json_file_text(j)))
    return 1;
  figures(o, "plot_adapt.py");
  std::printf("data and figures in %s\n", o.out.c_str());
  return 0;
}

int run_trajectories(const Options& o) {
  Scene scene;
  if (!load_scene(o, scene)) {
    return kExitBadInput;
  }
  if (!prepare_out(o)) {
    return 1;
  }
  const int games = o.games.value_or(scaled(o, kTrainGames));
  std::printf("robogame-sim trajectories: seed %llu, bases trained with %d games\n",
              static_cast<unsigned long long>(o.seed), games);
  struct Run {
    const char* name;
    PlayerPreset trainer;
    PlayerPreset player;
  };
  // Figure 9: a base trained by a skilled player, played by one who tries sideways moves; figure 10: a base
  // trained by an unskilled player, played by an unskilled one.
  for (const Run run : {Run{"skilled_db", PlayerPreset::kSkilled, PlayerPreset::kSideways},
                        Run{"unskilled_db", PlayerPreset::kUnskilled, PlayerPreset::kUnskilled}}) {
    auto cases = std::make_unique<CaseStore>(o.controller.cbr);
    play_on(o, scene, run.trainer, games, o.seed, *cases, o.learning_rate, nullptr,
            std::string("train ") + run.name);
    SimGameSettings g;
    g.base = o.controller;
    g.learning_rate = o.learning_rate;
    g.seed = o.seed + 7;
    auto ctrl = make_controller(g, *cases);
    SessionPlan plan;
    plan.preset = run.player;
    plan.games = 1;
    plan.seed = o.seed + 7;
    plan.max_sim_s = 900.0;
    Session session(scene, world_params(g), plan, *ctrl);
    std::ostringstream csv;
    csv << "t,robot_x,robot_y,robot_heading,person_x,person_y,person_heading,ball_in_cup,psi,state,"
           "sideways\n";
    double next = 0.0;
    bool started = false;
    const SessionResult r = session.run([&](const TickView& v) {
      started = started || !v.world.ball_in_cup() || v.world.person_distance() < 2.0;
      if (!started || v.world.time_s() < next)
        return;
      next = v.world.time_s() + 0.1;
      const core::Pose2& rp = v.world.robot().pose();
      const core::Pose2& pp = v.world.person().pose();
      csv << fmt_num(v.world.time_s()) << ',' << fmt_num(rp.position.x) << ',' << fmt_num(rp.position.y)
          << ',' << fmt_num(rp.heading) << ',' << fmt_num(pp.position.x) << ',' << fmt_num(pp.position.y)
          << ',' << fmt_num(pp.heading) << ',' << (v.world.ball_in_cup() ? 1 : 0) << ','
          << fmt_num(v.game.psi) << ',' << v.game.state << ','
          << (v.world.player().stepping_sideways() ? 1 : 0) << '\n';
    });
    if (!write(o.out + "/trajectory_" + run.name + ".csv", csv.str()))
      return 1;
    std::printf("%s: one game of a %s player, %.0f s%s\n", run.name,
                std::string(preset_name(run.player)).c_str(), r.sim_s, r.cut_short ? " (not finished)" : "");
  }
  figures(o, "plot_trajectories.py");
  std::printf("data and figures in %s\n", o.out.c_str());
  return 0;
}

int run_learning_rate(const Options& o) {
  Scene scene;
  if (!load_scene(o, scene)) {
    return kExitBadInput;
  }
  if (!prepare_out(o)) {
    return 1;
  }
  const int games = o.games.value_or(scaled(o, kScheduleGames));
  const int seeds = o.seeds.value_or(kLearningRateSeeds);
  std::printf(
      "robogame-sim learning-rate: seeds %llu..%llu, %d scripted games per run (a fifth needing 4 periods, "
      "then 1)\n",
      static_cast<unsigned long long>(o.seed), static_cast<unsigned long long>(o.seed + seeds - 1), games);
  std::ostringstream table;
  table << "L,n,sigma,sigma_min,sigma_max,runs\n";
  std::ostringstream runs;
  runs << "L,seed,n,sigma,mean_psi,games,games_positive,periods_negative\n";
  double sim_s = 0.0;
  double cpu_s = 0.0;
  for (const int L : {0, 20, 40, 60, 80, 100}) {
    double n_sum = 0.0;
    double sigma_sum = 0.0;
    double sigma_min = 1.0;
    double sigma_max = 0.0;
    for (int k = 0; k < seeds; ++k) {
      const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(k);
      auto cases = std::make_unique<CaseStore>(o.controller.cbr);
      LookupHistory history;
      const TrainResult r = play_on(o, scene, PlayerPreset::kSchedule, games, seed, *cases, L, nullptr,
                                    "L = " + std::to_string(L) + ", seed " + std::to_string(seed), 1,
                                    k == 0 ? &history : nullptr);
      const double sigma = psi_sigma(*cases);
      std::uint32_t negative = 0;
      for (const ControllerGame& g : r.session.controller_games) {
        negative += g.periods > 0 ? g.periods - 1 : 0;  // all but the last: it ended the game
      }
      runs << L << ',' << seed << ',' << r.cases << ',' << fmt_num(sigma) << ',' << fmt_num(r.mean_psi) << ','
           << r.session.games_done << ',' << r.session.games_positive << ',' << negative << '\n';
      n_sum += static_cast<double>(r.cases);
      sigma_sum += sigma;
      sigma_min = std::min(sigma_min, sigma);
      sigma_max = std::max(sigma_max, sigma);
      // The first seed's cases for figures 11 and 12.
      if (k == 0 &&
          (!write(o.out + "/learning_rate_L" + std::to_string(L) + "_cases.csv", cases_csv(*cases)) ||
           !write(o.out + "/learning_rate_L" + std::to_string(L) + "_lookups.csv", history.csv.str()))) {
        return 1;
      }
      sim_s += r.session.sim_s;
      cpu_s += r.session.cpu_s;
    }
    const double n_mean = n_sum / seeds;
    const double sigma_mean = sigma_sum / seeds;
    table << L << ',' << std::lround(n_mean) << ',' << fmt_num(sigma_mean) << ',' << fmt_num(sigma_min) << ','
          << fmt_num(sigma_max) << ',' << seeds << '\n';
    std::printf("L = %3d: n = %4.0f, sigma = %.3f (%.3f .. %.3f over %d runs)\n", L, n_mean, sigma_mean,
                sigma_min, sigma_max, seeds);
  }
  if (!write(o.out + "/learning_rate.csv", table.str()) ||
      !write(o.out + "/learning_rate_runs.csv", runs.str()))
    return 1;
  std::printf("speed: %.0f simulated s in %.2f s of CPU time: %.0fx real time on one core\n", sim_s, cpu_s,
              cpu_s > 0 ? sim_s / cpu_s : 0.0);
  figures(o, "plot_learning_rate.py");
  std::printf("data and figures in %s\n", o.out.c_str());
  return 0;
}

namespace {

// The population (docs/experiments.md, "Flow"): players of skill 0.1 to 0.9, each first at their skill for
// kPopulationGames games, then at a skill kSkillChange higher (below 0.5) or lower (from 0.5) for
// kPopulationChangeGames games.
constexpr int kPopulationPlayers = 20;
// challenge: games per point of the success curve, and its time limit (a player who rarely wins a period
// would otherwise play for hours at PSI 1).
constexpr int kChallengeGames = 8;
constexpr int kChallengeSkills = 9;
constexpr double kChallengeMaxS = 1500.0;
constexpr int kPopulationGames = 20;
constexpr int kPopulationChangeGames = 10;
constexpr double kSkillChange = 0.4;
// The levels before and after the change are the means over this many games; the crossing is judged on a
// moving average over kMidwayAverage games.
constexpr int kLevelGames = 5;
constexpr int kMidwayAverage = 3;

struct PlayedGame {
  int won = 0;     // evaluation periods that ended with the ball back
  int lost = 0;    // that expired
  double psi = 0;  // mean PSI over the game's Evaluate ticks (the challenge the robot set)
};

struct PopulationPlayer {
  double skill = 0.0;
  double changed_skill = 0.0;
  std::vector<PlayedGame> games;
  double sigma = 0.0;  // of the person's cases' PSI when the games at their own skill are done
  std::size_t cases = 0;
  bool cut_short = false;
};

double success_share(const std::vector<PlayedGame>& games, std::size_t from, std::size_t to) {
  int won = 0;
  int played = 0;
  for (std::size_t i = from; i < std::min(to, games.size()); ++i) {
    won += games[i].won;
    played += games[i].won + games[i].lost;
  }
  return played > 0 ? static_cast<double>(won) / played : 0.0;
}

double mean_game_psi(const std::vector<PlayedGame>& games, std::size_t from, std::size_t to) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = from; i < std::min(to, games.size()); ++i) {
    sum += games[i].psi;
    ++n;
  }
  return n > 0 ? sum / static_cast<double>(n) : 0.5;
}

}  // namespace

int games_to_midway(const std::vector<double>& game_psi, int change_at, int level_games, int average,
                    int direction) {
  const int n = static_cast<int>(game_psi.size());
  if (change_at < level_games || n - change_at < level_games) {
    return -1;
  }
  auto mean = [&](int from, int to) {
    double sum = 0.0;
    for (int i = from; i < to; ++i)
      sum += game_psi[static_cast<std::size_t>(i)];
    return sum / (to - from);
  };
  const double before = mean(change_at - level_games, change_at);
  const double after = mean(n - level_games, n);
  // Less than this between the levels is no change to follow.
  constexpr double kMinChange = 0.05;
  if (std::abs(after - before) < kMinChange) {
    return -1;
  }
  // A player who got better should get a harder game (higher PSI); PSI that went the other way did not
  // follow the change, however soon it got there.
  if ((direction > 0 && after < before) || (direction < 0 && after > before)) {
    return -1;
  }
  const double midway = 0.5 * (before + after);
  for (int g = change_at; g < n; ++g) {
    const double avg = mean(std::max(0, g - average + 1), g + 1);
    if ((after > before && avg >= midway) || (after < before && avg <= midway)) {
      return g - change_at + 1;
    }
  }
  return -1;
}

int run_population(const Options& o) {
  Scene scene;
  if (!load_scene(o, scene)) {
    return kExitBadInput;
  }
  if (!prepare_out(o)) {
    return 1;
  }
  const int players = std::max(2, static_cast<int>(std::lround(kPopulationPlayers * o.scale)));
  const int games = o.games.value_or(std::max(kLevelGames, scaled(o, kPopulationGames)));
  const int change_games = std::max(kLevelGames, scaled(o, kPopulationChangeGames));
  std::printf(
      "robogame-sim population: seed %llu, %d players of skill 0.1 to 0.9, %d games each, then %d "
      "after a skill change of %.1f, L = %d, PSI rules paper, success_band and adaptive_rate\n",
      static_cast<unsigned long long>(o.seed), players, games, change_games, kSkillChange, o.learning_rate);
  std::ostringstream table;
  table << "player,skill,rule,success_rate,games_to_midway,sigma\n";
  std::ostringstream per_game;
  per_game << "player,skill,rule,game,skill_played,periods_won,periods_lost,mean_psi\n";
  json::Object j;
  j["seed"] = o.seed;
  j["players"] = players;
  j["games"] = games;
  j["games_after_change"] = change_games;
  j["learning_rate"] = o.learning_rate;
  double sim_s = 0.0;
  double cpu_s = 0.0;
  for (const game::PsiRule rule :
       {game::PsiRule::kPaper, game::PsiRule::kSuccessBand, game::PsiRule::kAdaptiveRate}) {
    if (o.rule && *o.rule != rule) {
      continue;
    }
    const std::string rule_name = game::to_string(rule);
    controller::ControllerParams params = o.controller;
    params.game.psi_rule = rule;
    int in_band = 0;
    int followed = 0;
    int followed_any_direction = 0;
    int stable = 0;
    for (int k = 0; k < players; ++k) {
      PopulationPlayer p;
      p.skill = 0.1 + 0.8 * k / (players - 1);
      p.changed_skill = p.skill < 0.5 ? p.skill + kSkillChange : p.skill - kSkillChange;
      const auto id = static_cast<cbr::PlayerId>(k + 1);
      // The same player (seed) under every rule, so that the rules are compared on the same people.
      const std::uint64_t seed = o.seed * 1000 + static_cast<std::uint64_t>(k);
      auto cases = std::make_unique<CaseStore>(o.controller.cbr);
      SimGameSettings g;
      g.base = params;
      g.learning_rate = o.learning_rate;
      g.seed = seed;
      g.player = id;
      auto ctrl = make_controller(g, *cases);
      SessionPlan plan;
      plan.games = games + change_games;
      plan.seed = seed;
      plan.player_id = id;
      plan.max_sim_s = kMaxSessionS;
      plan.parts_of_game = [&p, games](int index) {
        return parts_at(index < games ? p.skill : p.changed_skill);
      };
      Session session(scene, world_params(g), plan, *ctrl);
      double psi_sum = 0.0;
      std::uint64_t psi_ticks = 0;
      std::uint32_t won_before = 0;
      std::uint32_t lost_before = 0;
      const std::string label = rule_name + " player " + std::to_string(k + 1);
      double next = 600.0;
      const SessionResult r = session.run([&](const TickView& v) {
        print_progress(o, label, plan.games, next, v);
        if (v.game.state == std::string_view("evaluate")) {
          psi_sum += v.game.psi;
          ++psi_ticks;
        }
        for (const game::GameEvent& e : v.out.events) {
          if (e.kind != game::EventKind::kGameEnded) {
            continue;
          }
          PlayedGame pg;
          pg.won = static_cast<int>(v.game.periods_won - won_before);
          pg.lost = static_cast<int>(v.game.periods_lost - lost_before);
          // A game handed back before Evaluate began keeps the previous game's challenge.
          pg.psi = psi_ticks > 0 ? psi_sum / static_cast<double>(psi_ticks)
                                 : (p.games.empty() ? 0.5 : p.games.back().psi);
          won_before = v.game.periods_won;
          lost_before = v.game.periods_lost;
          psi_sum = 0.0;
          psi_ticks = 0;
          p.games.push_back(pg);
          if (static_cast<int>(p.games.size()) == games) {
            std::vector<double> own;
            for (const cbr::Case& c : cases_of(*cases, id))
              own.push_back(c.psi);
            p.cases = own.size();
            p.sigma = sample_stddev(own);
          }
        }
      });
      p.cut_short = r.cut_short;
      sim_s += r.sim_s;
      cpu_s += r.cpu_s;
      std::vector<double> game_psi;
      for (const PlayedGame& pg : p.games)
        game_psi.push_back(pg.psi);
      // The success rate after adapting: the second half of the games at the player's own skill.
      const double success =
          success_share(p.games, static_cast<std::size_t>(games / 2), static_cast<std::size_t>(games));
      const int direction = p.changed_skill > p.skill ? 1 : -1;
      const int midway = games_to_midway(game_psi, games, kLevelGames, kMidwayAverage, direction);
      // The measure before it asked for the direction, for comparison (docs/experiments.md).
      const int midway_any = games_to_midway(game_psi, games, kLevelGames, kMidwayAverage, 0);
      table << k + 1 << ',' << fmt_num(p.skill) << ',' << rule_name << ',' << fmt_num(success) << ','
            << midway << ',' << fmt_num(p.sigma) << '\n';
      for (std::size_t i = 0; i < p.games.size(); ++i) {
        const PlayedGame& pg = p.games[i];
        per_game << k + 1 << ',' << fmt_num(p.skill) << ',' << rule_name << ',' << i + 1 << ','
                 << fmt_num(static_cast<int>(i) < games ? p.skill : p.changed_skill) << ',' << pg.won << ','
                 << pg.lost << ',' << fmt_num(pg.psi) << '\n';
      }
      in_band += success >= 0.4 && success <= 0.8 ? 1 : 0;
      followed += midway >= 1 && midway <= 5 ? 1 : 0;
      followed_any_direction += midway_any >= 1 && midway_any <= 5 ? 1 : 0;
      stable += p.sigma <= 0.15 ? 1 : 0;
      std::printf(
          "%-12s player %2d skill %.2f: success %.2f (games %d-%d), PSI %.2f -> %.2f, midway after %d "
          "game(s), sigma %.2f over %zu cases%s\n",
          rule_name.c_str(), k + 1, p.skill, success, games / 2 + 1, games,
          mean_game_psi(p.games, static_cast<std::size_t>(games - kLevelGames),
                        static_cast<std::size_t>(games)),
          mean_game_psi(p.games, p.games.size() - static_cast<std::size_t>(kLevelGames), p.games.size()),
          midway, p.sigma, p.cases, p.cut_short ? " (cut short)" : "");
    }
    j[rule_name + "_success_in_band"] = in_band;
    j[rule_name + "_midway_within_5"] = followed;
    j[rule_name + "_midway_within_5_either_direction"] = followed_any_direction;
    j[rule_name + "_sigma_at_most_0_15"] = stable;
    std::printf(
        "%s: %d of %d players with a success rate in [0.4, 0.8], %d followed the change within 5 "
        "games (%d in either direction), %d with sigma <= 0.15\n",
        rule_name.c_str(), in_band, players, followed, followed_any_direction, stable);
  }
  j["simulated_s"] = sim_s;
  j["cpu_s"] = cpu_s;
  if (!write(o.out + "/population.csv", table.str()) ||
      !write(o.out + "/population_games.csv", per_game.str()) ||
      !write(o.out + "/population.json", json_file_text(j)))
    return 1;
  std::printf("speed: %.0f simulated s in %.2f s of CPU time: %.0fx real time on one core\n", sim_s, cpu_s,
              cpu_s > 0 ? sim_s / cpu_s : 0.0);
  figures(o, "plot_population.py");
  std::printf("data and figures in %s\n", o.out.c_str());
  return 0;
}

int run_challenge(const Options& o) {
  Scene scene;
  if (!load_scene(o, scene)) {
    return kExitBadInput;
  }
  if (!prepare_out(o)) {
    return 1;
  }
  const int games = o.games.value_or(scaled(o, kChallengeGames));
  const std::vector<double> psis{0.0, 0.25, 0.5, 0.75, 1.0};
  // Skills 0.1 to 0.9 evenly spaced: nine at --scale 1, at least the two ends.
  const int skill_count = std::max(2, static_cast<int>(std::lround(kChallengeSkills * o.scale)));
  std::vector<double> skills;
  for (int k = 0; k < skill_count; ++k)
    skills.push_back(0.1 + 0.8 * k / (skill_count - 1));
  std::printf(
      "robogame-sim challenge: seed %llu, PSI held at 0, 0.25, 0.5, 0.75 and 1 (L = 0), players of skill "
      "0.1 to 0.9, %d games or %.0f simulated s per point\n",
      static_cast<unsigned long long>(o.seed), games, kChallengeMaxS);
  std::ostringstream csv;
  csv << "skill,psi,periods_won,periods_lost,success_rate,mean_distance_m,games\n";
  std::ostringstream matrix;
  matrix << "success per period  ";
  for (const double psi : psis)
    matrix << "  PSI " << fmt_num(psi);
  matrix << '\n';
  double sim_s = 0.0;
  double cpu_s = 0.0;
  for (std::size_t k = 0; k < skills.size(); ++k) {
    matrix << "skill " << fmt_num(skills[k]) << "           ";
    for (std::size_t i = 0; i < psis.size(); ++i) {
      // The same person (seed) at every PSI, so that the curve is one player's.
      const std::uint64_t seed = o.seed * 1000 + k;
      auto cases = std::make_unique<CaseStore>(o.controller.cbr);
      SimGameSettings g;
      g.base = o.controller;
      g.base.game.psi_rule = game::PsiRule::kPaper;
      g.base.game.initial_psi = static_cast<float>(psis[i]);
      g.learning_rate = 0;  // every case keeps the PSI it was made with: initial_psi
      g.seed = seed;
      auto ctrl = make_controller(g, *cases);
      SessionPlan plan;
      plan.games = games;
      plan.seed = seed;
      plan.max_sim_s = kChallengeMaxS;
      plan.parts_of_game = [skill = skills[k]](int) { return parts_at(skill); };
      Session session(scene, world_params(g), plan, *ctrl);
      std::uint32_t won = 0;
      std::uint32_t lost = 0;
      double distance_sum = 0.0;
      std::uint64_t distance_ticks = 0;
      const SessionResult r = session.run([&](const TickView& v) {
        won = v.game.periods_won;
        lost = v.game.periods_lost;
        if (v.game.state == std::string_view("evaluate")) {
          distance_sum += v.world.person_distance();
          ++distance_ticks;
        }
      });
      sim_s += r.sim_s;
      cpu_s += r.cpu_s;
      const double success = won + lost > 0 ? static_cast<double>(won) / (won + lost) : 0.0;
      const double distance = distance_ticks > 0 ? distance_sum / static_cast<double>(distance_ticks) : 0.0;
      csv << fmt_num(skills[k]) << ',' << fmt_num(psis[i]) << ',' << won << ',' << lost << ','
          << fmt_num(success) << ',' << fmt_num(distance) << ',' << r.games_done << '\n';
      char cell[32];
      std::snprintf(cell, sizeof cell, "  %4.2f (%3u)", success, won + lost);
      matrix << cell;
    }
    matrix << '\n';
  }
  std::printf("%s(periods in brackets)\n", matrix.str().c_str());
  if (!write(o.out + "/challenge.csv", csv.str())) {
    return 1;
  }
  std::printf("speed: %.0f simulated s in %.2f s of CPU time: %.0fx real time on one core\n", sim_s, cpu_s,
              cpu_s > 0 ? sim_s / cpu_s : 0.0);
  std::printf("data in %s\n", o.out.c_str());
  return 0;
}

int run_field(const Options& o) {
#ifdef ROBOGAME_SIM_HAVE_FIELD
  if (!prepare_out(o)) {
    return 1;
  }
  const field::FieldParams& params = o.controller.field;
  const field::GaussianSet set = field::interpolate(params, o.psi);
  // The person at the origin looking along +x, as in figures 3 and 4.
  constexpr std::size_t nx = 121;
  constexpr std::size_t ny = 101;
  constexpr double step = 0.05;
  const core::Vec2 origin{-2.5, -2.5};
  std::vector<double> grid(nx * ny);
  if (!field::sample_grid(set, core::Pose2{0.0, 0.0, 0.0}, origin, step, nx, ny, grid)) {
    std::fprintf(stderr, "robogame-sim: field: sampling failed\n");
    return 1;
  }
  std::ostringstream csv;
  csv << "# psi=" << fmt_num(o.psi) << " x0=" << fmt_num(origin.x) << " y0=" << fmt_num(origin.y)
      << " step=" << fmt_num(step) << " nx=" << nx << " ny=" << ny << "\n";
  std::size_t best = 0;
  for (std::size_t iy = 0; iy < ny; ++iy) {
    for (std::size_t ix = 0; ix < nx; ++ix) {
      csv << (ix ? "," : "") << fmt_num(grid[iy * nx + ix]);
      if (grid[iy * nx + ix] < grid[best])
        best = iy * nx + ix;
    }
    csv << '\n';
  }
  char name[64];
  std::snprintf(name, sizeof name, "/field_psi%.2f.csv", o.psi);
  if (!write(o.out + name, csv.str()))
    return 1;
  const double mx = origin.x + static_cast<double>(best % nx) * step;
  const double my = origin.y + static_cast<double>(best / nx) * step;
  std::printf("field at PSI %.2f: minimum %.3f at (%.2f, %.2f) m from the person, %.2f m away\n", o.psi,
              grid[best], mx, my, std::hypot(mx, my));
  figures(o, "plot_field.py");
  std::printf("data and figures in %s\n", o.out.c_str());
  return 0;
#else
  (void)o;
  std::fprintf(stderr, "robogame-sim: field needs firmware/field, which this build does not have yet\n");
  return 1;
#endif
}

// Opens the store at `path` for play --db, loads its case base into the controller and starts the writer.
// Each durable game prints `committed game ID` on its own line on stdout (from the writer thread; one
// printf call per line, so it never interleaves with the status lines). Returns the recorder, or nullptr
// (with the reason on stderr) when the file cannot be used.
std::unique_ptr<app::GameRecorder> open_recorder(const std::string& path, controller::Controller& ctrl) {
  app::GameRecorderParams params;
  params.store.database.path = path;
  // Simulated time starts at 0: the rows get wall times from the start of this run.
  auto recorder = app::GameRecorder::open(params, hal::wall_clock_ns(), [](store::GameId id) {
    std::printf("committed game %llu\n", static_cast<unsigned long long>(id));
    std::fflush(stdout);
  });
  if (!recorder->enabled()) {
    std::fprintf(stderr, "robogame-sim: %s: the store could not be opened (see the log line above)\n",
                 path.c_str());
    return nullptr;
  }
  const std::size_t loaded = recorder->load(ctrl);
  std::printf("store %s: %zu cases loaded, mean PSI %.2f\n", path.c_str(), loaded,
              ctrl.case_base().mean_psi());
  recorder->start();
  return recorder;
}

int run_play(const Options& o) {
  Scene scene;
  if (!load_scene(o, scene)) {
    return kExitBadInput;
  }
  if (!prepare_out(o)) {
    return 1;
  }
  const PlayerPreset preset = o.player.value_or(PlayerPreset::kImproving);
  const int games = o.games.value_or(10);
  const std::string player = o.player_parts ? o.player_name : std::string(preset_name(preset));
  std::printf("robogame-sim play: seed %llu, %s player, %d games, L = %d, scene %s\n",
              static_cast<unsigned long long>(o.seed), player.c_str(), games, o.learning_rate,
              scene.name.c_str());
  auto cases = std::make_unique<CaseStore>(o.controller.cbr);
  SimGameSettings g;
  g.base = o.controller;
  g.learning_rate = o.learning_rate;
  g.seed = o.seed;
  auto ctrl = make_controller(g, *cases);
  // --db: the case base and the game history live in a store file, through the service's own glue.
  std::unique_ptr<app::GameRecorder> recorder;
  if (!o.db.empty()) {
    recorder = open_recorder(o.db, *ctrl);
    if (!recorder) {
      return 1;
    }
  }
  SessionPlan plan;
  plan.preset = preset;
  plan.games = games;
  plan.seed = o.seed;
  plan.max_sim_s = kMaxSessionS;
  if (o.player_parts) {
    const SkillParts parts = *o.player_parts;
    plan.parts_of_game = [parts](int) { return parts; };
  }
  Session session(scene, world_params(g), plan, *ctrl);
  std::ostringstream csv;
  csv << "t,robot_x,robot_y,person_x,person_y,ball_in_cup,psi,state,game,face,period\n";
  // Every change of the head's expression, at the tick it happened (the trajectory is sampled).
  std::ostringstream face_csv;
  face_csv << "t,expression,situation,game\n";
  std::uint8_t shown_expression = face::kNoExpression;
  bool face_started = false;
  std::ostringstream games_csv;
  games_csv << "game,id,result,periods,started_s,ended_s,duration_s,mean_psi_after,cases_after\n";
  double next_status = 1.0;
  double next_sample = 0.0;
  double started_at = 0.0;
  int ended = 0;
  core::TimePoint last_now{};
  const SessionResult r = session.run([&](const TickView& v) {
    if (recorder) {
      recorder->record(v.in, v.out);
      last_now = v.in.now;
    }
    const double t = v.world.time_s();
    const std::string_view face_name = o.controller.face.name_of(v.out.face.expression);
    if (!face_started || v.out.face.expression != shown_expression) {
      face_started = true;
      shown_expression = v.out.face.expression;
      face_csv << fmt_num(t) << ',' << (face_name.empty() ? "-" : face_name) << ','
               << face::to_string(v.out.face.situation) << ',' << v.games_done + 1 << '\n';
    }
    for (const game::GameEvent& e : v.out.events) {
      if (e.kind == game::EventKind::kGameStarted) {
        started_at = t;
      } else if (e.kind == game::EventKind::kGameEnded) {
        // The controller's result, after it applied the game's last period to the case base.
        ++ended;
        games_csv << ended << ',' << e.game_id << ',' << game::to_string(e.result) << ',' << e.count << ','
                  << fmt_num(started_at) << ',' << fmt_num(t) << ',' << fmt_num(t - started_at) << ','
                  << fmt_num(cases->mean_psi()) << ',' << cases->size() << '\n';
        if (!o.quiet) {
          std::printf("game %d of %d: %s after %.0f s and %u period(s); database: %zu cases, mean PSI %.2f\n",
                      ended, games, game::to_string(e.result), t - started_at, e.count, cases->size(),
                      cases->mean_psi());
        }
      }
    }
    if (t >= next_sample) {
      next_sample = t + 0.1;
      csv << fmt_num(t) << ',' << fmt_num(v.world.robot().pose().position.x) << ','
          << fmt_num(v.world.robot().pose().position.y) << ',' << fmt_num(v.world.person().pose().position.x)
          << ',' << fmt_num(v.world.person().pose().position.y) << ',' << (v.world.ball_in_cup() ? 1 : 0)
          << ',' << fmt_num(v.game.psi) << ',' << v.game.state << ',' << v.games_done + 1 << ','
          << (face_name.empty() ? "-" : face_name) << ',' << v.game.period << '\n';
    }
    if (!o.quiet && t >= next_status) {
      next_status += 1.0;
      std::printf(
          "t %5.0fs  game %2d/%d  %-10s psi %.2f  dist %4.2f m  ball %-6s  player %-10s periods won %u lost "
          "%u  face %s\n",
          t, std::min(v.games_done + 1, games), games, std::string(v.game.state).c_str(), v.game.psi,
          v.world.person_distance(), v.world.ball_in_cup() ? "cup" : "player",
          std::string(phase_name(v.world.player().phase())).c_str(), v.game.periods_won, v.game.periods_lost,
          face_name.empty() ? "-" : std::string(face_name).c_str());
    }
  });
  if (recorder && !recorder->close(last_now, *ctrl)) {
    std::fprintf(stderr, "robogame-sim: %s: not every game could be committed\n", o.db.c_str());
    return 1;
  }
  json::Object j;
  j["player"] = player;
  j["seed"] = o.seed;
  j["games_planned"] = games;
  j["games_done"] = r.games_done;
  j["games_positive"] = r.games_positive;
  j["learning_rate"] = o.learning_rate;
  j["mean_psi"] = cases->mean_psi();
  j["cases"] = cases->size();
  j["simulated_s"] = r.sim_s;
  j["speed_factor"] = r.speed_factor;
  if (!write(o.out + "/play_trajectory.csv", csv.str()) ||
      !write(o.out + "/play_games.csv", games_csv.str()) ||
      !write(o.out + "/play_face.csv", face_csv.str()) || !write(o.out + "/play.json", json_file_text(j)) ||
      !write(o.out + "/play_cases.csv", cases_csv(*cases))) {
    return 1;
  }
  std::printf(
      "summary: %d of %d games played in %.0f simulated s (%d with the ball back); database: %zu cases, mean "
      "PSI %.2f\n",
      r.games_done, games, r.sim_s, r.games_positive, cases->size(), cases->mean_psi());
  print_speed(r);
  figures(o, "plot_play.py");
  std::printf("figures and data in %s\n", o.out.c_str());
  return 0;
}

int run_all(const Options& opts) {
  Options o = opts;
  for (const double psi : {0.0, 1.0}) {
    o.psi = psi;
    if (const int rc = run_field(o); rc != 0)
      return rc;
  }
  for (const PlayerPreset p : {PlayerPreset::kUnskilled, PlayerPreset::kSkilled}) {
    o.player = p;
    if (const int rc = run_train(o); rc != 0)
      return rc;
  }
  o.player.reset();
  if (const int rc = run_adapt(o); rc != 0)
    return rc;
  if (const int rc = run_trajectories(o); rc != 0)
    return rc;
  return run_learning_rate(o);
}

}  // namespace robogame::sim
