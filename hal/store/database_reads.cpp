// The reads: start-up's case base and game ids, robogame-tool's tables and reports.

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

using namespace detail;

Status Database::max_game_id(GameId& out) {
  out = 0;
  Statement st(db_, "SELECT coalesce(max(id), 0) FROM games");
  const int rc = st.prepare_rc() == SQLITE_OK ? st.step() : st.prepare_rc();
  if (rc != SQLITE_ROW) {
    return error("read largest game id", rc);
  }
  out = static_cast<GameId>(st.i64(0));
  return Status::ok();
}

Status Database::load_cases(cbr::PlayerId player, std::span<cbr::Case> out, std::size_t& count,
                            std::size_t& total) {
  count = 0;
  total = 0;
  return for_each_case([&](const CaseUpdate& u) {
    if (player != 0 && u.value.player != player) {
      return;
    }
    ++total;
    if (count < out.size()) {
      out[count++] = u.value;
    }
  });
}

Status Database::for_each_case(const std::function<void(const CaseUpdate&)>& visit) {
  CaseState state;
  Statement st(db_, kSelectCases);
  if (Status s = verified_rows(
          st, "cases",
          [&](const Statement& row, std::string& what) {
            CaseUpdate u;
            if (!read_case(row, u)) {
              what = "(player " + std::to_string(u.value.player) + ", id " + std::to_string(u.value.id) + ")";
              return false;
            }
            state.upsert(u);
            return true;
          },
          fail_with_sqlite_error());
      !s.is_ok()) {
    return s;
  }
  std::int64_t seq = 0;
  if (const int rc = apply_case_log(db_, state, seq); rc == SQLITE_CORRUPT) {
    return Status::error(StatusCode::kCorrupt, "case_log row " + std::to_string(seq) + " is damaged");
  } else if (rc != SQLITE_DONE) {
    return error("read case log", rc);
  }
  for (const CaseUpdate& u : state.sorted()) {
    visit(u);
  }
  return Status::ok();
}

Status Database::for_each_game(cbr::PlayerId player, const std::function<void(const StoredGame&)>& visit) {
  return games_where(player == 0, player, visit);
}

Status Database::for_each_game_of_player(cbr::PlayerId player,
                                         const std::function<void(const StoredGame&)>& visit) {
  return games_where(false, player, visit);
}

Status Database::games_where(bool all, cbr::PlayerId player,
                             const std::function<void(const StoredGame&)>& visit) {
  const std::string sql = std::string(kSelectGames) + " WHERE ?1 OR player = ?2 ORDER BY id";
  Statement st(db_, sql.c_str());
  if (st.prepare_rc() != SQLITE_OK) {
    return error("read games", st.prepare_rc());
  }
  st.bind(1, std::int64_t{all ? 1 : 0});
  st.bind(2, static_cast<std::int64_t>(player));
  return verified_rows(
      st, "games",
      [&](const Statement& row, std::string& what) {
        StoredGame g;
        if (!read_game(row, g)) {
          what = std::to_string(g.id);
          return false;
        }
        visit(g);
        return true;
      },
      fail_with_sqlite_error());
}

Status Database::players(std::vector<PlayerRecord>& out) {
  out.clear();
  Statement st(db_, kSelectPlayers);
  return verified_rows(
      st, "players",
      [&](const Statement& row, std::string& what) {
        PlayerRecord p;
        if (!read_player(row, p)) {
          what = std::to_string(p.id);
          return false;
        }
        out.push_back(p);
        return true;
      },
      fail_with_sqlite_error());
}

Status Database::psi_history(GameId game, std::vector<PsiSample>& out) {
  out.clear();
  const std::string sql = std::string(kSelectPsi) + " WHERE game = ? ORDER BY period";
  Statement st(db_, sql.c_str());
  if (st.prepare_rc() != SQLITE_OK) {
    return error("read PSI history", st.prepare_rc());
  }
  st.bind(1, static_cast<std::int64_t>(game));
  return verified_rows(
      st, "psi_history",
      [&](const Statement& row, std::string& what) {
        GameId g = 0;
        PsiSample s;
        if (!read_psi(row, g, s)) {
          what = "of game " + std::to_string(game) + " period " + std::to_string(s.period);
          return false;
        }
        out.push_back(s);
        return true;
      },
      fail_with_sqlite_error());
}

Status Database::path(GameId game, std::vector<PathSample>& out) {
  out.clear();
  const std::string sql = std::string(kSelectPaths) + " WHERE game = ?";
  Statement st(db_, sql.c_str());
  if (st.prepare_rc() != SQLITE_OK) {
    return error("read path", st.prepare_rc());
  }
  st.bind(1, static_cast<std::int64_t>(game));
  const int rc = st.step();
  if (rc == SQLITE_DONE) {
    return Status::ok();
  }
  if (rc != SQLITE_ROW) {
    return error("read path", rc);
  }
  GameId g = 0;
  std::int64_t samples = 0;
  std::span<const std::byte> blob;
  if (!read_path_row(st, g, samples, blob) || !decode_path(blob, out) ||
      static_cast<std::int64_t>(out.size()) != samples) {
    out.clear();
    return Status::error(StatusCode::kCorrupt, "path of game " + std::to_string(game) + " is damaged");
  }
  return Status::ok();
}

Status Database::has_game(GameId game, bool& out) {
  out = false;
  Statement st(db_, "SELECT 1 FROM games WHERE id = ?");
  st.bind(1, static_cast<std::int64_t>(game));
  const int rc = st.prepare_rc() == SQLITE_OK ? st.step() : st.prepare_rc();
  if (rc != SQLITE_ROW && rc != SQLITE_DONE) {
    return error("look up game", rc);
  }
  out = rc == SQLITE_ROW;
  return Status::ok();
}

}  // namespace robogame::store
