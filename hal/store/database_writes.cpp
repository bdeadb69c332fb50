// The writes: one transaction per event (a player, a period, a game end, marking interrupted games) and
// the inserts they are made of.

#include <sqlite3.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "hal/store/database.hpp"
#include "hal/store/database_internal.hpp"
#include "hal/store/path_codec.hpp"

namespace robogame::store {
namespace detail {

int insert_player(sqlite3* db, const PlayerRecord& p) {
  Statement st(db, "INSERT OR REPLACE INTO players(id, name, created_wall_ns, crc) VALUES(?, ?, ?, ?)");
  st.bind(1, static_cast<std::int64_t>(p.id));
  st.bind(2, p.name);
  st.bind(3, p.created_wall_ns);
  st.bind(4, static_cast<std::int64_t>(crc_of(p)));
  return st.prepare_rc() == SQLITE_OK ? st.step() : st.prepare_rc();
}

int insert_game(sqlite3* db, const StoredGame& g) {
  Statement st(db,
               "INSERT OR REPLACE INTO games(id, player, start_wall_ns, end_wall_ns, duration_ns, result,"
               " evaluation_periods, psi_start, psi_end, crc) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  st.bind(1, static_cast<std::int64_t>(g.id));
  st.bind(2, static_cast<std::int64_t>(g.player));
  st.bind(3, g.start_wall_ns);
  st.bind(4, g.end_wall_ns);
  st.bind(5, g.duration_ns);
  st.bind(6, game_result_name(g.result));
  st.bind(7, static_cast<std::int64_t>(g.evaluation_periods));
  st.bind(8, static_cast<double>(g.psi_start));
  st.bind(9, static_cast<double>(g.psi_end));
  st.bind(10, static_cast<std::int64_t>(crc_of(g)));
  return st.prepare_rc() == SQLITE_OK ? st.step() : st.prepare_rc();
}

int insert_cases(sqlite3* db, std::span<const CaseUpdate> cases) {
  Statement st(
      db,
      "INSERT OR REPLACE INTO cases(player, id, x_bits, y_bits, heading_bits, psi_bits, visits, updated_ns,"
      " updated_wall_ns, crc) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (st.prepare_rc() != SQLITE_OK) {
    return st.prepare_rc();
  }
  for (const CaseUpdate& u : cases) {
    const cbr::Case& c = u.value;
    st.bind(1, static_cast<std::int64_t>(c.player));
    st.bind(2, static_cast<std::int64_t>(c.id));
    st.bind_bits(3, c.x);
    st.bind_bits(4, c.y);
    st.bind_bits(5, c.heading);
    st.bind_bits(6, c.psi);
    st.bind(7, static_cast<std::int64_t>(c.visits));
    st.bind(8, c.updated_ns);
    st.bind(9, u.wall_ns);
    st.bind(10, static_cast<std::int64_t>(crc_of(u)));
    if (const int rc = st.step(); rc != SQLITE_DONE) {
      return rc;
    }
    st.reset();
  }
  return SQLITE_DONE;
}

// Deletes the cases with these ids, whoever's they are (case ids are unique within a case base, which holds
// every player's cases), in one pass over the table: the key is (player, id), so a statement per id would
// scan it once per id.
int delete_cases(sqlite3* db, std::span<const cbr::CaseId> ids) {
  if (ids.empty()) {
    return SQLITE_DONE;
  }
  std::string list = "[";
  for (const cbr::CaseId id : ids) {
    list += std::to_string(id);
    list += ',';
  }
  list.back() = ']';
  Statement st(db, "DELETE FROM cases WHERE id IN (SELECT value FROM json_each(?))");
  st.bind(1, list.c_str());
  return st.prepare_rc() == SQLITE_OK ? st.step() : st.prepare_rc();
}

// Appends one row to the case log with the next sequence number.
int append_case_log(sqlite3* db, std::span<const std::byte> blob) {
  std::int64_t seq = 1;
  {
    Statement st(db, "SELECT coalesce(max(seq), 0) + 1 FROM case_log");
    const int rc = st.prepare_rc() == SQLITE_OK ? st.step() : st.prepare_rc();
    if (rc != SQLITE_ROW) {
      return rc;
    }
    seq = st.i64(0);
  }
  Statement st(db, "INSERT INTO case_log(seq, data, crc) VALUES(?, ?, ?)");
  st.bind(1, seq);
  st.bind_blob(2, blob);
  st.bind(3, static_cast<std::int64_t>(crc_of_log(seq, blob)));
  return st.prepare_rc() == SQLITE_OK ? st.step() : st.prepare_rc();
}

int count_rows(sqlite3* db, const char* sql, std::int64_t& n) {
  Statement st(db, sql);
  const int rc = st.prepare_rc() == SQLITE_OK ? st.step() : st.prepare_rc();
  n = rc == SQLITE_ROW ? st.i64(0) : 0;
  return rc == SQLITE_ROW ? SQLITE_DONE : rc;
}

int insert_psi(sqlite3* db, GameId game, const PsiSample& s) {
  Statement st(db, "INSERT OR REPLACE INTO psi_history(game, period, t_ms, psi, crc) VALUES(?, ?, ?, ?, ?)");
  st.bind(1, static_cast<std::int64_t>(game));
  st.bind(2, static_cast<std::int64_t>(s.period));
  st.bind(3, static_cast<std::int64_t>(s.t_ms));
  st.bind(4, static_cast<double>(s.psi));
  st.bind(5, static_cast<std::int64_t>(crc_of(game, s)));
  return st.prepare_rc() == SQLITE_OK ? st.step() : st.prepare_rc();
}

int insert_path(sqlite3* db, GameId game, std::int64_t samples, std::span<const std::byte> blob) {
  Statement st(db, "INSERT OR REPLACE INTO paths(game, samples, data, crc) VALUES(?, ?, ?, ?)");
  st.bind(1, static_cast<std::int64_t>(game));
  st.bind(2, samples);
  st.bind_blob(3, blob);
  st.bind(4, static_cast<std::int64_t>(crc_of_path(game, samples, blob)));
  return st.prepare_rc() == SQLITE_OK ? st.step() : st.prepare_rc();
}

}  // namespace detail

using namespace detail;

Status Database::running_games(std::vector<GameId>& ids) {
  ids.clear();
  return for_each_game(0, [&](const StoredGame& g) {
    if (g.result == GameResult::kRunning) {
      ids.push_back(g.id);
    }
  });
}

Status Database::mark_games_abandoned(std::span<const GameId> ids, std::uint64_t& n) {
  n = 0;
  if (ids.empty()) {
    return Status::ok();
  }
  std::vector<StoredGame> running;
  if (Status s = for_each_game(0,
                               [&](const StoredGame& g) {
                                 if (g.result == GameResult::kRunning &&
                                     std::find(ids.begin(), ids.end(), g.id) != ids.end()) {
                                   running.push_back(g);
                                 }
                               });
      !s.is_ok()) {
    return s;
  }
  if (running.empty()) {
    return Status::ok();
  }
  Transaction transaction(*this, "begin marking interrupted games");
  if (!transaction.begun().is_ok()) {
    return transaction.begun();
  }
  Statement st(db_, "UPDATE games SET result = ?, crc = ? WHERE id = ?");
  for (StoredGame g : running) {
    g.result = GameResult::kAbandoned;
    st.bind(1, game_result_name(g.result));
    st.bind(2, static_cast<std::int64_t>(crc_of(g)));
    st.bind(3, static_cast<std::int64_t>(g.id));
    if (const int rc = st.step(); rc != SQLITE_DONE) {
      return error("mark interrupted game abandoned", rc);
    }
    st.reset();
  }
  if (Status s = transaction.commit("commit marking interrupted games"); !s.is_ok()) {
    return s;
  }
  n = running.size();
  return Status::ok();
}

Status Database::upsert_player(const PlayerRecord& player) {
  Transaction transaction(*this, "begin player");
  if (!transaction.begun().is_ok()) {
    return transaction.begun();
  }
  if (const int rc = insert_player(db_, player); rc != SQLITE_DONE) {
    return error("store player", rc);
  }
  return transaction.commit("commit player");
}

Status Database::commit_evaluation(GameId game, const PsiSample& psi, std::span<const CaseUpdate> cases,
                                   const StoredGame* started, std::span<const cbr::CaseId> removed) {
  if (started != nullptr && started->id == 0) {
    return Status::error(StatusCode::kInvalid, "game id 0 is reserved");
  }
  Transaction transaction(*this, "begin evaluation");
  if (!transaction.begun().is_ok()) {
    return transaction.begun();
  }
  if (started != nullptr) {
    StoredGame running = *started;
    running.result = GameResult::kRunning;
    if (const int rc = insert_game(db_, running); rc != SQLITE_DONE) {
      return error("store game start", rc);
    }
  }
  if (Status s = write_period(game, &psi, cases, removed); !s.is_ok()) {
    return s;
  }
  return transaction.commit("commit evaluation");
}

Status Database::commit_game_end(const StoredGame& game, std::span<const PathSample> path,
                                 const PsiSample* last_psi, std::span<const CaseUpdate> last_cases,
                                 std::span<const cbr::CaseId> removed) {
  if (game.id == 0 || game.result == GameResult::kRunning) {
    return Status::error(StatusCode::kInvalid, "a finished game needs an id and a result");
  }
  std::vector<std::byte> blob;
  encode_path(path, blob);
  Transaction transaction(*this, "begin game end");
  if (!transaction.begun().is_ok()) {
    return transaction.begun();
  }
  if (last_psi != nullptr) {
    if (Status s = write_period(game.id, last_psi, last_cases, removed); !s.is_ok()) {
      return s;
    }
  }
  if (const int rc = insert_game(db_, game); rc != SQLITE_DONE) {
    return error("store game result", rc);
  }
  if (const int rc = insert_path(db_, game.id, static_cast<std::int64_t>(path.size()), blob);
      rc != SQLITE_DONE) {
    return error("store path", rc);
  }
  return transaction.commit("commit game end");
}

}  // namespace robogame::store
