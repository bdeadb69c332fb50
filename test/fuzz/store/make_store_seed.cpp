// Writes seeds of fuzz_store's corpus: a small store as the service leaves it (a player, games with their
// evaluation periods, cases and a path), checkpointed into the one file. Usage: make_store_seed OUT
// (not part of a run; the seeds are committed).

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "hal/store/database.hpp"

namespace store = robogame::store;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_store_seed OUT\n");
    return 2;
  }
  const std::string out = argv[1];
  const std::string work = out + ".work";
  std::filesystem::remove(work);
  store::DatabaseParams params;
  params.path = work;
  std::unique_ptr<store::Database> db;
  store::OpenReport report;
  if (store::Status s = store::Database::open(params, db, report); !s.is_ok()) {
    std::fprintf(stderr, "make_store_seed: %s\n", s.message.c_str());
    return 1;
  }
  store::PlayerRecord player;
  player.id = 3;
  std::snprintf(player.name, sizeof player.name, "seed player");
  player.created_wall_ns = 1'700'000'000'000'000'000;
  bool ok = db->upsert_player(player).is_ok();
  for (store::GameId game = 1; game <= 2 && ok; ++game) {
    store::StoredGame g;
    g.id = game;
    g.player = player.id;
    g.start_wall_ns = player.created_wall_ns + static_cast<std::int64_t>(game) * 60'000'000'000;
    std::vector<store::CaseUpdate> cases(3);
    for (std::size_t i = 0; i < cases.size(); ++i) {
      cases[i].value.id = static_cast<robogame::cbr::CaseId>(game * 10 + i);
      cases[i].value.player = player.id;
      cases[i].value.x = 1.0F + 0.1F * static_cast<float>(i);
      cases[i].value.y = -0.2F;
      cases[i].value.psi = 0.4F + 0.1F * static_cast<float>(i);
      cases[i].value.visits = 1;
      cases[i].wall_ns = g.start_wall_ns;
    }
    store::PsiSample psi{0, 15000, 0.55F};
    ok = db->commit_evaluation(game, psi, cases, &g).is_ok();
    std::vector<store::PathSample> path(4);
    for (std::size_t i = 0; i < path.size(); ++i) {
      path[i].t_ms = static_cast<std::int32_t>(i * 250);
      path[i].person_x = 1.5F;
      path[i].person_y = 0.1F * static_cast<float>(i);
      path[i].robot_heading = 0.05F * static_cast<float>(i);
    }
    g.end_wall_ns = g.start_wall_ns + 30'000'000'000;
    g.duration_ns = 30'000'000'000;
    g.result = game == 1 ? store::GameResult::kPositive : store::GameResult::kNegative;
    g.evaluation_periods = 1;
    g.psi_end = 0.6F;
    ok = ok && db->commit_game_end(g, path).is_ok();
  }
  if (ok) {
    ok =
        sqlite3_exec(db->handle(), "PRAGMA wal_checkpoint(TRUNCATE)", nullptr, nullptr, nullptr) == SQLITE_OK;
  }
  db.reset();
  std::filesystem::remove(work + "-wal");
  std::filesystem::remove(work + ".lock");
  std::filesystem::rename(work, out);
  std::printf("make_store_seed: %s, %ju bytes\n", ok ? "written" : "FAILED",
              static_cast<std::uintmax_t>(std::filesystem::file_size(out)));
  return ok ? 0 : 1;
}
