// robogame-tool db-fill: a new game database with N synthetic cases, for measuring the service with a full
// case base (docs/rig.md: resident memory with 10 000 cases loaded).
//   db-fill PATH --cases N [--players P] [--seed S]
// The cases go in through hal/store's own writer (Store: one game per player, its cases submitted as
// evaluation periods), so the file is exactly what a service that had learnt them would have written.
// Exit codes: 0 written, 1 the store refused or failed, 2 bad usage (including an existing PATH).

#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "app/cli/cli.hpp"
#include "app/robogame-tool/command.hpp"
#include "hal/store/store.hpp"

namespace robogame::tool {
namespace {

// Cases per submitted evaluation: below the store's max_cases_per_evaluation (2048) and, at 16 a message,
// within its 256-message queue.
constexpr std::size_t kCasesPerEvaluation = 2000;

int usage_error(const std::string& why) {
  std::fprintf(stderr, "robogame-tool db-fill: %s\n", why.c_str());
  return 2;
}

struct FillOptions {
  std::string path;
  std::uint64_t cases = 0;
  std::uint64_t players = 4;
  std::uint64_t seed = 1;
};

std::int64_t wall_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Where players stand relative to the robot while they play: 0.6 to 3 m in front and to the sides, any body
// heading, a PSI spread around the middle.
cbr::Case synthetic_case(cbr::CaseId id, cbr::PlayerId player, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> range(0.6F, 3.0F);
  std::uniform_real_distribution<float> bearing(-2.0F, 2.0F);
  std::uniform_real_distribution<float> heading(-3.14159F, 3.14159F);
  std::uniform_real_distribution<float> psi(0.05F, 0.95F);
  std::uniform_int_distribution<std::uint32_t> visits(1, 40);
  cbr::Case c;
  c.id = id;
  c.player = player;
  const float r = range(rng);
  const float b = bearing(rng);
  c.x = r * std::cos(b);
  c.y = r * std::sin(b);
  c.heading = heading(rng);
  c.psi = psi(rng);
  c.visits = visits(rng);
  return c;
}

int run_db_fill(const FillOptions& o) {
  const std::string& path = o.path;
  const std::uint64_t cases = o.cases;
  const std::uint64_t players = o.players;
  const std::uint64_t seed = o.seed;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    return usage_error("'" + path + "' exists; db-fill writes a new database only");
  }

  store::StoreParams params;
  params.database.path = path;
  std::uint64_t durable = 0;
  params.on_game_durable = [&durable](store::GameId) { ++durable; };
  store::Status status;
  store::OpenReport report;
  std::unique_ptr<store::Store> db = store::Store::open(params, status, report);
  if (!status.is_ok()) {
    std::fprintf(stderr, "robogame-tool db-fill: %s: %s\n", path.c_str(), status.message.c_str());
    return 1;
  }
  db->start();

  std::mt19937_64 rng(seed);
  std::vector<store::CaseUpdate> batch;
  batch.reserve(kCasesPerEvaluation);
  const std::int64_t wall = wall_now_ns();
  cbr::CaseId next_id = 1;
  std::uint64_t submitted = 0;
  for (std::uint64_t p = 0; p < players; ++p) {
    const auto player = static_cast<cbr::PlayerId>(p + 1);
    // Player p gets an equal share; the first ones take the remainder.
    const std::uint64_t share = cases / players + (p < cases % players ? 1 : 0);
    store::PlayerRecord record;
    record.id = player;
    std::snprintf(record.name, sizeof record.name, "synthetic %u", player);
    record.created_wall_ns = wall;
    store::StoredGame game;
    game.id = db->reserve_game_id();
    game.player = player;
    game.start_wall_ns = wall;
    bool ok = db->submit_player(record) == store::SubmitResult::kQueued &&
              db->submit_game_start(game) == store::SubmitResult::kQueued;
    std::uint32_t period = 0;
    for (std::uint64_t done = 0; ok && done < share; ++period) {
      batch.clear();
      while (batch.size() < kCasesPerEvaluation && done < share) {
        batch.push_back({synthetic_case(next_id++, player, rng), wall});
        ++done;
      }
      const store::PsiSample psi{period, static_cast<std::int32_t>(period * 25'000), 0.5F};
      ok = db->submit_evaluation(game.id, psi, batch) == store::SubmitResult::kQueued;
      // The queue holds one evaluation of this size: let the writer take it before the next.
      ok = ok && db->wait_idle(std::chrono::seconds(60));
      submitted += ok ? batch.size() : 0;
    }
    game.end_wall_ns = wall;
    game.duration_ns = static_cast<std::int64_t>(period) * 25'000'000'000LL;
    game.result = store::GameResult::kPositive;
    game.evaluation_periods = period;
    ok = ok && db->submit_game_end(game) == store::SubmitResult::kQueued &&
         db->wait_idle(std::chrono::seconds(60));
    if (!ok) {
      std::fprintf(stderr, "robogame-tool db-fill: %s: the store refused or failed (%s)\n", path.c_str(),
                   db->last_error().empty() ? "queue full or timed out" : db->last_error().c_str());
      return 1;
    }
  }
  const store::StoreCounters c = db->counters();
  db.reset();  // commits what is left and closes the file
  if (c.events_lost != 0 || c.cases_dropped != 0 || durable != players) {
    std::fprintf(
        stderr,
        "robogame-tool db-fill: %s: %llu events lost, %llu cases dropped, %llu of %llu games durable\n",
        path.c_str(), static_cast<unsigned long long>(c.events_lost),
        static_cast<unsigned long long>(c.cases_dropped), static_cast<unsigned long long>(durable),
        static_cast<unsigned long long>(players));
    return 1;
  }
  std::printf("%s: %llu cases of %llu players in %llu games, %llu bytes written\n", path.c_str(),
              static_cast<unsigned long long>(submitted), static_cast<unsigned long long>(players),
              static_cast<unsigned long long>(players), static_cast<unsigned long long>(c.bytes_written));
  return 0;
}

CommandRun setup_db_fill(CLI::App& command) {
  auto o = std::make_shared<FillOptions>();
  command.add_option("PATH", o->path, "the new database (must not exist)")->required();
  command.add_option("--cases", o->cases, "synthetic cases, 1 to 1000000")
      ->option_text("N")
      ->required()
      ->transform(cli::integer_in(1, 1'000'000));
  command.add_option("--players", o->players, "players sharing them, 1 to 10000 (default 4)")
      ->option_text("P")
      ->transform(cli::integer_in(1, 10'000));
  command.add_option("--seed", o->seed, "random seed (default 1)")
      ->option_text("S")
      ->transform(cli::unsigned_integer());
  return [o] { return run_db_fill(*o); };
}

const CommandRegistration kRegistration{
    {"db-fill", "a new database with N synthetic cases (memory measurements with a full case base)",
     setup_db_fill}};

}  // namespace
}  // namespace robogame::tool
