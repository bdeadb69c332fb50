// The store glue (app/game_store) in the service's loop: ServiceLoop ticks with a synthetic clock against
// the built-in world's scripted player, so that real games are played by the real controller; the store
// is a real SQLite file in a temporary folder. What is asserted is what the database holds afterwards,
// read back through hal/store, against what the on_durable callback reported.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include "app/game_store/game_recorder.hpp"
#include "app/robogame/builtin_world.hpp"
#include "app/robogame/service_loop.hpp"
#include "hal/store/database.hpp"
#include "hal/store/io_vfs.hpp"
#include "test/support/alloc_counter.hpp"
#include "test/support/fault_vfs.hpp"

namespace robogame::app {
namespace {

namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() {
    path_ = fs::path(::testing::TempDir()) /
            ("robogame_recorder_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const fs::path& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  fs::path path_;
};

// What the database holds, read back through hal/store.
struct Stored {
  std::vector<store::StoredGame> games;
  std::size_t cases = 0;
  std::vector<std::size_t> psi_samples;   // per game
  std::vector<std::size_t> path_samples;  // per game
};

Stored read_back(const std::string& path) {
  Stored s;
  std::unique_ptr<store::Database> db;
  const store::Status st = store::Database::open_read_only(path, db);
  EXPECT_TRUE(st.is_ok()) << st.message;
  if (!st.is_ok()) {
    return s;
  }
  EXPECT_TRUE(db->for_each_game(0, [&](const store::StoredGame& g) { s.games.push_back(g); }).is_ok());
  EXPECT_TRUE(db->for_each_case([&](const store::CaseUpdate&) { ++s.cases; }).is_ok());
  for (const store::StoredGame& g : s.games) {
    std::vector<store::PsiSample> psi;
    std::vector<store::PathSample> samples;
    EXPECT_TRUE(db->psi_history(g.id, psi).is_ok());
    EXPECT_TRUE(db->path(g.id, samples).is_ok());
    s.psi_samples.push_back(psi.size());
    s.path_samples.push_back(samples.size());
  }
  return s;
}

// The service's loop with the scripted player and a recorder, stepped with a synthetic clock.
class RecordedService {
 public:
  explicit RecordedService(const std::string& db_path,
                           const std::function<void(GameRecorderParams&)>& adjust = {},
                           const controller::ControllerParams& controller_params = {}) {
    GameRecorderParams params;
    params.store.database.path = db_path;
    if (adjust) {
      adjust(params);
    }
    recorder_ = GameRecorder::open(params, 1'700'000'000'000'000'000, [this](store::GameId id) {
      std::lock_guard lock(mutex_);
      committed_.push_back(id);
    });
    BuiltinPlayerParams player;
    player.enabled = true;
    world_ = std::make_unique<BuiltinWorld>(player);
    loop_ = std::make_unique<ServiceLoop>(ServiceLoopParams{50.0, 3600.0}, controller_params, *world_,
                                          ServiceLoopLinks{nullptr, nullptr, recorder_.get()});
    loaded_ = recorder_->load(loop_->controller());
  }

  void tick() {
    loop_->tick(now_, now_, 0);
    now_ += loop_->period();
    most_changes_in_a_tick_ = std::max(most_changes_in_a_tick_, loop_->last_outputs().case_changes.size());
  }
  // Ticks until `n` games have ended in all (the player handed the ball back and the game, after its cup
  // settle time, saw it). Returns whether they did.
  bool play_games(std::uint64_t n) {
    for (int i = 0; i < 200'000 && recorder_->counters().games_ended < n; ++i) {
      tick();
    }
    return recorder_->counters().games_ended >= n;
  }
  bool run_until_state(game::State s) {
    for (int i = 0; i < 50'000 && loop_->last_outputs().telemetry.state != s; ++i) {
      tick();
    }
    return loop_->last_outputs().telemetry.state == s;
  }
  std::vector<store::GameId> committed() {
    std::lock_guard lock(mutex_);
    return committed_;
  }

  std::unique_ptr<GameRecorder> recorder_;
  std::unique_ptr<BuiltinWorld> world_;
  std::unique_ptr<ServiceLoop> loop_;
  std::size_t loaded_ = 0;
  std::size_t most_changes_in_a_tick_ = 0;  // in Outputs::case_changes
  core::TimePoint now_ = core::time_from_ns(1'000'000'000);

 private:
  std::mutex mutex_;
  std::vector<store::GameId> committed_;
};

TEST(GameRecorder, TheGamesInTheDatabaseAreExactlyTheOnesReportedCommitted) {
  TempDir dir;
  const std::string path = dir.file("robogame.db");
  std::vector<store::GameId> committed;
  std::size_t cases_in_base = 0;
  {
    RecordedService service(path);
    EXPECT_EQ(service.loaded_, 0U);
    service.recorder_->start();
    // Three games: won in the first period, after one lost period, after two lost periods.
    ASSERT_TRUE(service.play_games(3));
    // A fourth game under way when the service stops: stored as abandoned.
    ASSERT_TRUE(service.run_until_state(game::State::kEvaluate));
    EXPECT_TRUE(service.recorder_->close(service.now_, service.loop_->controller()));
    committed = service.committed();
    cases_in_base = service.loop_->controller().case_base().size();
    const GameRecorderCounters& c = service.recorder_->counters();
    EXPECT_EQ(c.games_started, 4U);
    EXPECT_EQ(c.games_ended, 4U);
    EXPECT_EQ(c.refused, 0U);
    EXPECT_GT(c.case_updates, 0U);
  }
  const Stored s = read_back(path);
  std::vector<store::GameId> stored;
  for (const store::StoredGame& g : s.games) {
    stored.push_back(g.id);
  }
  std::sort(committed.begin(), committed.end());
  EXPECT_EQ(stored, committed);
  ASSERT_EQ(s.games.size(), 4U);
  EXPECT_EQ(stored, (std::vector<store::GameId>{1, 2, 3, 4}));
  const store::GameResult positive = store::GameResult::kPositive;
  EXPECT_EQ(s.games[0].result, positive);
  EXPECT_EQ(s.games[1].result, positive);
  EXPECT_EQ(s.games[2].result, positive);
  EXPECT_EQ(s.games[3].result, store::GameResult::kAbandoned);
  // Periods played: the hold times of the scripted player (5 s, 25 s, 45 s against 20 s periods).
  EXPECT_EQ(s.games[0].evaluation_periods, 1U);
  EXPECT_EQ(s.games[1].evaluation_periods, 2U);
  EXPECT_EQ(s.games[2].evaluation_periods, 3U);
  EXPECT_EQ(s.psi_samples[0], 1U);
  EXPECT_EQ(s.psi_samples[1], 2U);
  EXPECT_EQ(s.psi_samples[2], 3U);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_GT(s.path_samples[i], 10U) << "game " << i + 1;
    EXPECT_GT(s.games[i].duration_ns, 0) << "game " << i + 1;
    EXPECT_GE(s.games[i].end_wall_ns, s.games[i].start_wall_ns);
  }
  // Every case the controller learnt is stored (no eviction in a base this size).
  EXPECT_GT(s.cases, 0U);
  EXPECT_EQ(s.cases, cases_in_base);
}

TEST(GameRecorder, ASecondStartLoadsTheCaseBaseAndContinuesTheGameIds) {
  TempDir dir;
  const std::string path = dir.file("robogame.db");
  std::vector<cbr::Case> first_cases;
  {
    RecordedService service(path);
    service.recorder_->start();
    ASSERT_TRUE(service.play_games(2));
    ASSERT_TRUE(service.run_until_state(game::State::kRoam));
    EXPECT_TRUE(service.recorder_->close(service.now_, service.loop_->controller()));
    const auto cases = service.loop_->controller().case_base().cases();
    first_cases.assign(cases.begin(), cases.end());
    EXPECT_EQ(service.committed(), (std::vector<store::GameId>{1, 2}));
  }
  ASSERT_FALSE(first_cases.empty());
  RecordedService second(path);
  EXPECT_EQ(second.loaded_, first_cases.size());
  const cbr::CaseBase& base = second.loop_->controller().case_base();
  ASSERT_EQ(base.size(), first_cases.size());
  auto by_id = [](const cbr::Case& a, const cbr::Case& b) { return a.id < b.id; };
  std::vector<cbr::Case> reloaded(base.cases().begin(), base.cases().end());
  std::sort(reloaded.begin(), reloaded.end(), by_id);
  std::sort(first_cases.begin(), first_cases.end(), by_id);
  for (std::size_t i = 0; i < reloaded.size(); ++i) {
    EXPECT_EQ(reloaded[i].id, first_cases[i].id);
    EXPECT_EQ(reloaded[i].psi, first_cases[i].psi);  // bit-exact
    EXPECT_EQ(reloaded[i].x, first_cases[i].x);
    EXPECT_EQ(reloaded[i].visits, first_cases[i].visits);
  }
  second.recorder_->start();
  ASSERT_TRUE(second.play_games(1));
  ASSERT_TRUE(second.run_until_state(game::State::kRoam));
  EXPECT_TRUE(second.recorder_->close(second.now_, second.loop_->controller()));
  EXPECT_EQ(second.committed(), (std::vector<store::GameId>{3}));
  EXPECT_EQ(read_back(path).games.size(), 3U);
}

TEST(GameRecorder, ADamagedFileIsMovedAsideWithOneLogLineAndTheGameStartsEmpty) {
  TempDir dir;
  const std::string path = dir.file("robogame.db");
  {
    std::ofstream f(path, std::ios::binary);
    f << std::string(4096, 'x');
  }
  std::ostringstream log;
  auto previous = spdlog::default_logger();
  spdlog::set_default_logger(
      std::make_shared<spdlog::logger>("capture", std::make_shared<spdlog::sinks::ostream_sink_mt>(log)));
  {
    RecordedService service(path);
    EXPECT_TRUE(service.recorder_->enabled());
    EXPECT_EQ(service.loaded_, 0U);
    EXPECT_EQ(service.loop_->controller().case_base().size(), 0U);
    service.recorder_->start();
    ASSERT_TRUE(service.play_games(1));
    ASSERT_TRUE(service.run_until_state(game::State::kRoam));
    EXPECT_TRUE(service.recorder_->close(service.now_, service.loop_->controller()));
    EXPECT_EQ(service.committed(), (std::vector<store::GameId>{1}));
  }
  spdlog::set_default_logger(previous);
  std::size_t moved_lines = 0;
  std::size_t error_lines = 0;
  std::istringstream lines(log.str());
  for (std::string line; std::getline(lines, line);) {
    moved_lines += line.find("moved it aside to") != std::string::npos ? 1 : 0;
    error_lines += line.find("[error]") != std::string::npos ? 1 : 0;
  }
  EXPECT_EQ(moved_lines, 1U) << log.str();
  EXPECT_EQ(error_lines, 1U) << log.str();
  std::size_t aside = 0;
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("robogame.db.corrupt-", 0) == 0 && name.find("-wal") == std::string::npos) {
      ++aside;
      EXPECT_EQ(fs::file_size(entry.path()), 4096U) << "the damaged file, as it was";
    }
  }
  EXPECT_EQ(aside, 1U);
  EXPECT_EQ(read_back(path).games.size(), 1U);
}

// Captures the default logger's lines for its lifetime.
class LogCapture {
 public:
  LogCapture() : previous_(spdlog::default_logger()) {
    spdlog::set_default_logger(
        std::make_shared<spdlog::logger>("capture", std::make_shared<spdlog::sinks::ostream_sink_mt>(log_)));
  }
  ~LogCapture() { spdlog::set_default_logger(previous_); }
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;
  std::string text() const { return log_.str(); }
  // The lines that contain `needle`.
  std::vector<std::string> lines_with(const std::string& needle) const {
    std::vector<std::string> out;
    std::istringstream lines(log_.str());
    for (std::string line; std::getline(lines, line);) {
      if (line.find(needle) != std::string::npos) {
        out.push_back(line);
      }
    }
    return out;
  }

 private:
  std::ostringstream log_;
  std::shared_ptr<spdlog::logger> previous_;
};

// Issue 19, case 12: the health line said "store: ok" while events_lost was 1.
TEST(GameRecorder, TheHealthLineSaysDegradedOnceAnEventWasLost) {
  TempDir dir;
  const std::string path = dir.file("robogame.db");
  store::testing::FaultVfs::instance().clear_faults();
  RecordedService service(path, [](GameRecorderParams& p) {
    p.store.database.vfs = store::testing::FaultVfs::instance().name();
    p.store.commit_attempts = 1;
    p.store.retry_backoff = std::chrono::milliseconds(1);
  });
  service.recorder_->start();
  LogCapture log;
  service.recorder_->log_health();
  EXPECT_EQ(std::string(service.recorder_->health()), "ok");
  store::testing::FaultPlan failing;
  failing.write = {0, 1'000'000, EIO};
  store::testing::FaultVfs::instance().set_plan(failing);
  ASSERT_TRUE(service.play_games(1));
  for (int i = 0; i < 1000 && service.recorder_->store_counters().events_lost == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  store::testing::FaultVfs::instance().clear_faults();
  ASSERT_GT(service.recorder_->store_counters().events_lost, 0U);
  service.recorder_->log_health();
  const std::vector<std::string> health = log.lines_with("games_started=");
  ASSERT_EQ(health.size(), 2U) << log.text();
  EXPECT_NE(health[0].find("store: ok "), std::string::npos) << health[0];
  EXPECT_NE(health[1].find("store: degraded "), std::string::npos) << health[1];
  EXPECT_EQ(health[1].find("events_lost=0 "), std::string::npos) << health[1];
}

// Issue 19, case 12: an existing file of 0 bytes (a failed copy, a truncation) was taken as a new
// database without a word.
TEST(GameRecorder, AnEmptyExistingFileIsTakenAsNewWithAWarning) {
  TempDir dir;
  const std::string path = dir.file("robogame.db");
  std::ofstream(path, std::ios::binary).close();
  ASSERT_EQ(fs::file_size(path), 0U);
  LogCapture log;
  {
    RecordedService service(path);
    EXPECT_TRUE(service.recorder_->enabled());
    EXPECT_EQ(service.loaded_, 0U);
  }
  const std::vector<std::string> warnings = log.lines_with("exists but is empty");
  ASSERT_EQ(warnings.size(), 1U) << log.text();
  EXPECT_NE(warnings[0].find("[warning]"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find(path), std::string::npos) << warnings[0];
}

TEST(GameRecorder, RecordingAGameAllocatesNothing) {
  TempDir dir;
  RecordedService service(dir.file("robogame.db"));
  service.tick();  // first tick: start-up work allowed
  std::size_t allocations = 0;
  {
    // The store is not started yet: its writer thread (which allocates) does not run, and the events of
    // one game fit in its queue.
    test::AllocationScope scope;
    if (!service.play_games(1)) {
      ADD_FAILURE() << "no game";
    }
    allocations = scope.allocations();
  }
  EXPECT_EQ(allocations, 0U);
  EXPECT_EQ(service.recorder_->counters().games_ended, 1U);
  EXPECT_EQ(service.recorder_->counters().refused, 0U);
  EXPECT_TRUE(service.recorder_->close(service.now_,
                                       service.loop_->controller()));  // starts the writer, commits, closes
  EXPECT_EQ(service.committed(), (std::vector<store::GameId>{1}));
}

// Sorted by id, every field: what the case base holds, or what the file holds.
std::vector<cbr::Case> by_id(std::vector<cbr::Case> cases) {
  std::sort(cases.begin(), cases.end(), [](const cbr::Case& a, const cbr::Case& b) { return a.id < b.id; });
  return cases;
}

void expect_same_cases(const std::vector<cbr::Case>& got, const std::vector<cbr::Case>& want,
                       const std::string& when) {
  ASSERT_EQ(got.size(), want.size()) << when;
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].id, want[i].id) << when;
    EXPECT_EQ(got[i].player, want[i].player) << when;
    EXPECT_EQ(got[i].x, want[i].x) << when;  // bit-exact
    EXPECT_EQ(got[i].y, want[i].y) << when;
    EXPECT_EQ(got[i].heading, want[i].heading) << when;
    EXPECT_EQ(got[i].psi, want[i].psi) << when;
    EXPECT_EQ(got[i].visits, want[i].visits) << when;
    EXPECT_EQ(got[i].updated_ns, want[i].updated_ns) << when;
  }
}

// The live file's cases, read through a copy that the store's writer writes to `copy` (the store holds
// the file itself exclusively).
std::vector<cbr::Case> cases_in_file(store::Store& live, const std::string& copy) {
  std::vector<cbr::Case> out;
  std::unique_ptr<store::Database> db;
  store::Status st = live.write_copy(copy, std::chrono::seconds(10));
  if (st.is_ok()) {
    st = store::Database::open_copy(copy, db);
  }
  EXPECT_TRUE(st.is_ok()) << st.message;
  if (st.is_ok()) {
    EXPECT_TRUE(db->for_each_case([&](const store::CaseUpdate& u) { out.push_back(u.value); }).is_ok());
  }
  return by_id(out);
}

// A base far smaller than what the player explores evicts cases all the time. The removals go into the
// period's transaction (the recorder's drain, then the store), so after every acknowledged commit the
// file holds exactly the core's base, and a restart loads that base, case by case.
TEST(GameRecorder, EvictedCasesLeaveTheFileSoItHoldsExactlyTheCoresBase) {
  TempDir dir;
  const std::string path = dir.file("robogame.db");
  constexpr std::size_t kCapacity = 24;
  auto base = std::make_unique<cbr::CaseBaseStorage<kCapacity>>();
  store::StoreParams params;
  params.database.path = path;
  params.database.case_log_fold_rows = 5;  // folds every few periods: both halves of the file are checked
  store::Status status;
  store::OpenReport report;
  auto st = store::Store::open(params, status, report);
  ASSERT_TRUE(status.is_ok()) << status.message;
  st->start();
  std::vector<cbr::CaseChange> exported(64);
  std::vector<store::CaseUpdate> updates(64);
  std::vector<cbr::CaseId> removed(64);
  std::uint64_t removals_stored = 0;
  std::uint32_t step = 0;
  core::TimePoint now = core::time_from_ns(1'000'000'000);
  for (int g = 0; g < 12; ++g) {
    const store::GameId id = st->reserve_game_id();
    store::StoredGame game;
    game.id = id;
    game.player = 1 + static_cast<cbr::PlayerId>(g % 2);
    ASSERT_EQ(st->submit_game_start(game), store::SubmitResult::kQueued);
    for (std::uint32_t period = 0; period < 3; ++period) {
      base->begin_period();
      for (int k = 0; k < 9; ++k, ++step) {
        // Positions on a wide grid (cells 1 m apart), so most observations need a case of their own.
        const cbr::Observation obs{game.player, 0.5F + static_cast<float>(step * 7 % 11),
                                   -3.0F + static_cast<float>(step * 5 % 7), 0.0F};
        ASSERT_TRUE(base->observe(obs, 0.5F, now).ok);
        now += core::from_seconds(0.5);
      }
      base->end_period(period % 2 == 0 ? cbr::Outcome::kPositive : cbr::Outcome::kNegative, 40, now);
      // As the controller hands them out on the tick of the period's end.
      const std::size_t n = base->export_changes(exported);
      EXPECT_EQ(base->pending_changes(), 0U);
      const SplitChanges d = split_case_changes(std::span<const cbr::CaseChange>(exported.data(), n), updates,
                                                removed, 1'700'000'000'000'000'000);
      EXPECT_EQ(d.updates + d.removed, n);
      removals_stored += d.removed;
      const store::PsiSample psi{period, static_cast<std::int32_t>(period * 1000), 0.5F};
      const std::span<const store::CaseUpdate> u(updates.data(), d.updates);
      const std::span<const cbr::CaseId> r(removed.data(), d.removed);
      if (period == 2) {
        game.result = store::GameResult::kPositive;
        game.evaluation_periods = 3;
        ASSERT_EQ(st->submit_game_end(game, psi, u, r), store::SubmitResult::kQueued);
      } else {
        ASSERT_EQ(st->submit_evaluation(id, psi, u, r), store::SubmitResult::kQueued);
      }
      ASSERT_TRUE(st->wait_idle(std::chrono::seconds(30)));
      const std::vector<cbr::Case> core(base->cases().begin(), base->cases().end());
      expect_same_cases(cases_in_file(*st, dir.file("copy-" + std::to_string(step) + ".db")), by_id(core),
                        "game " + std::to_string(g) + " period " + std::to_string(period));
    }
  }
  EXPECT_GT(base->counters().evicted, 50U);
  EXPECT_EQ(base->counters().removals_dropped, 0U);
  EXPECT_GT(removals_stored, 50U);
  EXPECT_EQ(st->counters().games_durable, 12U);
  EXPECT_EQ(st->counters().cases_dropped, 0U);
  EXPECT_EQ(st->counters().events_lost, 0U);
  const std::vector<cbr::Case> core = by_id({base->cases().begin(), base->cases().end()});
  st.reset();

  // Restart: the file's cases fit the arena exactly, and load into an empty base as they were.
  st = store::Store::open(params, status, report);
  ASSERT_TRUE(status.is_ok()) << status.message;
  std::vector<cbr::Case> arena(kCapacity);
  std::size_t count = 0;
  std::size_t total = 0;
  ASSERT_TRUE(st->load_cases(0, arena, count, total).is_ok());
  EXPECT_EQ(total, core.size());
  EXPECT_EQ(count, total);
  auto reloaded = std::make_unique<cbr::CaseBaseStorage<kCapacity>>();
  for (std::size_t i = 0; i < count; ++i) {
    EXPECT_EQ(reloaded->load(arena[i]), cbr::LoadStatus::kOk);
  }
  expect_same_cases(by_id({reloaded->cases().begin(), reloaded->cases().end()}), core, "after the restart");
}

// The cases of a closed file, sorted by id.
std::vector<cbr::Case> cases_in_closed_file(const std::string& path) {
  std::vector<cbr::Case> out;
  std::unique_ptr<store::Database> db;
  const store::Status st = store::Database::open_read_only(path, db);
  EXPECT_TRUE(st.is_ok()) << st.message;
  if (st.is_ok()) {
    EXPECT_TRUE(db->for_each_case([&](const store::CaseUpdate& u) { out.push_back(u.value); }).is_ok());
  }
  return by_id(out);
}

// Plays `games` games, then a game cut short by the stop, and checks that the file holds the core's base
// field by field: a change lost between the core and the file (more in one tick than the core hands out,
// more than the recorder's buffers) shows as a missing or stale case.
void expect_every_change_stored(RecordedService& service, const std::string& path, std::uint64_t games) {
  service.recorder_->start();
  ASSERT_TRUE(service.play_games(games));
  ASSERT_TRUE(service.run_until_state(game::State::kEvaluate));
  for (int i = 0; i < 100; ++i) {
    service.tick();  // new cases in a period the stop cuts short
  }
  EXPECT_TRUE(service.recorder_->close(service.now_, service.loop_->controller()));
  const cbr::CaseBase& base = service.loop_->controller().case_base();
  const std::vector<cbr::Case> core = by_id({base.cases().begin(), base.cases().end()});
  EXPECT_EQ(base.pending_changes(), 0U);
  EXPECT_EQ(service.recorder_->counters().refused, 0U);
  const std::vector<cbr::Case> file = cases_in_closed_file(path);
  expect_same_cases(file, core, "after the stop");
}

// Cases 2 mm wide: the scripted player's walk makes a new case on almost every tick of Evaluate, so a lost
// period of 20 s ends with about a thousand changed cases, far more than one tick hands out. The rest
// comes on the next ticks and is stored apart; none is lost.
TEST(GameRecorder, MoreCaseChangesThanOneTickHandsOutAreAllStored) {
  TempDir dir;
  const std::string path = dir.file("robogame.db");
  controller::ControllerParams tiny_cases;
  tiny_cases.cbr.position_radius_m = 0.002;
  RecordedService service(path, {}, tiny_cases);
  expect_every_change_stored(service, path, 2);  // the second game loses its first period
  EXPECT_EQ(service.most_changes_in_a_tick_, controller::Controller::kCaseChangesPerTick);
  EXPECT_GT(service.recorder_->counters().cases_apart, controller::Controller::kCaseChangesPerTick);
  EXPECT_GT(service.loop_->controller().case_base().size(), 2 * controller::Controller::kCaseChangesPerTick);
}

// The carry-over and the cases stored apart on the loop's side allocate nothing either (the store not
// started, as in RecordingAGameAllocatesNothing: its writer thread allocates).
TEST(GameRecorder, CarriedOverCaseChangesAllocateNothing) {
  TempDir dir;
  controller::ControllerParams tiny_cases;
  tiny_cases.cbr.position_radius_m = 0.002;
  RecordedService service(dir.file("robogame.db"), {}, tiny_cases);
  service.tick();  // first tick: start-up work allowed
  std::size_t allocations = 0;
  {
    test::AllocationScope scope;
    if (!service.play_games(2)) {
      ADD_FAILURE() << "no games";
    }
    allocations = scope.allocations();
  }
  EXPECT_EQ(allocations, 0U);
  EXPECT_EQ(service.most_changes_in_a_tick_, controller::Controller::kCaseChangesPerTick);
  EXPECT_GT(service.recorder_->counters().cases_apart, 0U);
  EXPECT_TRUE(service.recorder_->close(service.now_, service.loop_->controller()));
}

// Buffers of 7 cases (max_cases_per_evaluation): a period's changes go in several transactions, none lost.
TEST(GameRecorder, MoreCaseChangesThanTheRecordersBuffersAreAllStored) {
  TempDir dir;
  const std::string path = dir.file("robogame.db");
  RecordedService service(path, [](GameRecorderParams& p) { p.store.max_cases_per_evaluation = 7; });
  expect_every_change_stored(service, path, 3);
  EXPECT_GT(service.most_changes_in_a_tick_, 7U);
  EXPECT_GT(service.recorder_->counters().cases_apart, 0U);
  EXPECT_EQ(service.recorder_->store_counters().cases_dropped, 0U);
}

}  // namespace
}  // namespace robogame::app
