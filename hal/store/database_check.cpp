// Checking a file (start-up, robogame-tool db check) and salvaging the verified rows of a damaged one.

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

#include <spdlog/spdlog.h>
#include "hal/store/database.hpp"
#include "hal/store/database_internal.hpp"

#include <climits>
#include <filesystem>
#include <system_error>

#include "hal/store/path_codec.hpp"

namespace robogame::store {
namespace detail {
namespace {

// One table as salvage reads it: the columns of its row reader, its key (one column, or two for the
// WITHOUT ROWID tables) and where the reading resumes after a damaged spot.
struct SalvageTable {
  const char* name;
  const char* select;  // the row reader's columns, FROM the table, no ORDER BY
  const char* key;     // "id" or "player, id"
  bool two_column_key;
};
constexpr SalvageTable kSalvageTables[] = {
    {"players", "SELECT id, name, created_wall_ns, crc FROM players", "id", false},
    {"cases", kSelectCases, "player, id", true},
    {"games", kSelectGames, "id", false},
    {"psi_history", kSelectPsi, "game, period", true},
    {"case_log", "SELECT seq, data, crc FROM case_log", "seq", false},
    {"paths", kSelectPaths, "game", false},
};

std::int64_t saturating_add(std::int64_t a, std::int64_t b) {
  return a > INT64_MAX - b ? INT64_MAX : a + b;
}

// Reads `table` of `db` row by row in key order and hands each row to `copy` (which returns SQLite's code
// for the insert, SQLITE_DONE or SQLITE_OK). A read error (a damaged page) does not end the table: the
// reading resumes at the smallest key after the damage from which SQLite can read again (found by probing
// in doubling steps, then bisecting), so the rows on sound pages beyond the damage are still found.
// Returns SQLITE_OK, or the first failing code of `copy`.
template <typename Copy>
int salvage_table(sqlite3* db, const SalvageTable& table, Copy&& copy) {
  const auto sql_with = [&](const char* op) {
    return std::string(table.select) + " WHERE (" + table.key + ") " + op + " (" +
           (table.two_column_key ? "?1, ?2" : "?2") + ") ORDER BY " + table.key;
  };
  const std::string after = sql_with(">");
  const std::string from = sql_with(">=");  // after a damaged spot: the seek must not land on it again
  // Keys are ids, periods and sequence numbers, never negative: reading starts after (-1, -1).
  std::int64_t k1 = -1;
  std::int64_t k2 = -1;
  bool inclusive = false;
  const auto query = [&](Statement& st, std::int64_t a, std::int64_t b) {
    if (table.two_column_key) {
      st.bind(1, a);
    }
    st.bind(2, b);
  };
  // Whether reading can start at (a, b): the first step gives a row or the end, not an error.
  const auto readable_from = [&](std::int64_t a, std::int64_t b) {
    Statement st(db, from.c_str());
    query(st, a, b);
    const int rc = st.prepare_rc() == SQLITE_OK ? st.step() : st.prepare_rc();
    return rc == SQLITE_ROW || rc == SQLITE_DONE;
  };
  // The smallest x > start with readable(x) (along one key column), or false.
  const auto next_readable = [&](std::int64_t start, const auto& readable, std::int64_t& out) {
    std::int64_t lo = start;
    std::int64_t hi = start;
    for (std::int64_t step = 1;; step *= 2) {
      if (step > (std::int64_t{1} << 40)) {
        return false;
      }
      hi = saturating_add(start, step);
      if (readable(hi)) {
        break;
      }
      lo = hi;
    }
    while (hi - lo > 1) {
      const std::int64_t mid = lo + (hi - lo) / 2;
      (readable(mid) ? hi : lo) = mid;
    }
    out = hi;
    return true;
  };
  constexpr int kMaxDamagedSpots = 64;  // per table: damage is local
  for (int spots = 0; spots < kMaxDamagedSpots; ++spots) {
    Statement st(db, (inclusive ? from : after).c_str());
    if (st.prepare_rc() != SQLITE_OK) {
      return SQLITE_OK;  // the table cannot be read at all: nothing to salvage from it
    }
    query(st, k1, k2);
    inclusive = false;
    int rc = SQLITE_ROW;
    while ((rc = st.step()) == SQLITE_ROW) {
      k1 = table.two_column_key ? st.i64(0) : k1;
      k2 = st.i64(table.two_column_key ? 1 : 0);
      if (const int copied = copy(st); copied != SQLITE_DONE && copied != SQLITE_OK) {
        return copied;
      }
    }
    if (rc == SQLITE_DONE) {
      return SQLITE_OK;
    }
    std::int64_t next = 0;
    const auto k2_readable = [&](std::int64_t x) { return readable_from(k1, x); };
    const auto k1_readable = [&](std::int64_t x) { return readable_from(x, 0); };
    if (next_readable(k2, k2_readable, next)) {
      k2 = next;
    } else if (table.two_column_key && next_readable(k1, k1_readable, next)) {
      k1 = next;
      k2 = 0;
    } else {
      return SQLITE_OK;  // nothing readable after the damage
    }
    inclusive = true;
  }
  return SQLITE_OK;
}

}  // namespace

// Puts back the schema rows of the known tables in a scratch copy of a damaged file (opened with
// writable_schema): a row whose name is one of ours gets our CREATE statement; a row whose name is garbled
// gets the name and statement of the table that has its root page in a file built by the migrations. A
// flipped byte in the schema text then costs nothing: the b-trees under it are intact. Returns the number
// of rows rewritten.
int repair_schema(sqlite3* db) {
  std::vector<SchemaRow> canonical;
  if (!canonical_schema(canonical)) {
    return 0;
  }
  struct Found {
    std::int64_t rowid;
    std::string type, name, sql;
    std::int64_t rootpage;
  };
  std::vector<Found> found;
  {
    Statement st(db, "SELECT rowid, type, name, tbl_name, rootpage, sql FROM sqlite_schema");
    while (st.prepare_rc() == SQLITE_OK && st.step() == SQLITE_ROW) {
      const auto text = [&](int col) { return std::string(st.text(col) != nullptr ? st.text(col) : ""); };
      // A name and tbl_name that disagree are as garbled as a wrong name.
      found.push_back({st.i64(0), text(1), text(2) == text(3) ? text(2) : std::string(), text(5), st.i64(4)});
    }
  }
  std::vector<bool> taken(canonical.size(), false);
  std::vector<int> match(found.size(), -1);
  for (std::size_t f = 0; f < found.size(); ++f) {
    for (std::size_t c = 0; c < canonical.size(); ++c) {
      if (!taken[c] && found[f].name == canonical[c].name) {
        match[f] = static_cast<int>(c);
        taken[c] = true;
      }
    }
  }
  for (std::size_t f = 0; f < found.size(); ++f) {
    for (std::size_t c = 0; c < canonical.size() && match[f] < 0; ++c) {
      if (!taken[c] && found[f].rootpage == canonical[c].rootpage) {
        match[f] = static_cast<int>(c);
        taken[c] = true;
      }
    }
  }
  int rewritten = 0;
  for (std::size_t f = 0; f < found.size(); ++f) {
    if (match[f] < 0) {
      continue;
    }
    const SchemaRow& want = canonical[static_cast<std::size_t>(match[f])];
    if (found[f].type == "table" && found[f].name == want.name && found[f].sql == want.sql) {
      continue;
    }
    Statement st(
        db, "UPDATE sqlite_schema SET type = 'table', name = ?1, tbl_name = ?1, sql = ?2 WHERE rowid = ?3");
    st.bind(1, want.name.c_str());
    st.bind(2, want.sql.c_str());
    st.bind(3, found[f].rowid);
    if (st.prepare_rc() == SQLITE_OK && st.step() == SQLITE_DONE) {
      ++rewritten;
    }
  }
  return rewritten;
}

// Opens a scratch copy (`scratch`, with its -wal) of the moved-aside file `damaged` for salvage: schema
// errors ignored (writable_schema) and the schema rows of our tables put back (repair_schema). The copy
// keeps the moved-aside file exactly as it was found. Returns the handle, or nullptr when nothing can be
// opened.
sqlite3* open_salvage_copy(const std::string& damaged, const std::string& scratch) {
  std::error_code ec;
  std::filesystem::copy_file(damaged, scratch, std::filesystem::copy_options::overwrite_existing, ec);
  if (ec) {
    spdlog::warn("store: cannot copy {} for salvage: {}", damaged, ec.message());
    return nullptr;
  }
  if (std::filesystem::exists(damaged + "-wal", ec)) {
    std::filesystem::copy_file(damaged + "-wal", scratch + "-wal",
                               std::filesystem::copy_options::overwrite_existing, ec);
  }
  const auto open_copy = [&]() -> sqlite3* {
    sqlite3* db = nullptr;
    if (sqlite3_open_v2(scratch.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
      sqlite3_close_v2(db);
      return nullptr;
    }
    sqlite3_extended_result_codes(db, 1);
    sqlite3_exec(db, "PRAGMA writable_schema=ON", nullptr, nullptr, nullptr);
    return db;
  };
  sqlite3* db = open_copy();
  if (db != nullptr && repair_schema(db) > 0) {
    sqlite3_close_v2(db);  // the next connection parses the repaired schema
    db = open_copy();
  }
  return db;
}

void remove_salvage_copy(const std::string& scratch) {
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
    ::unlink((scratch + suffix).c_str());
  }
}

}  // namespace detail

using namespace detail;

Status Database::check() {
  return check_as_of(kSchemaVersion);
}

Status Database::check_as_of(std::int64_t version) {
  {
    Statement st(db_, "PRAGMA quick_check");
    if (st.prepare_rc() != SQLITE_OK) {
      return error("quick_check", st.prepare_rc());
    }
    std::string problems;
    int rc = SQLITE_ROW;
    int rows = 0;
    while ((rc = st.step()) == SQLITE_ROW) {
      const char* line = st.text(0);
      if (line != nullptr && std::strcmp(line, "ok") != 0 && ++rows <= 3) {
        problems += (problems.empty() ? "" : "; ") + std::string(line);
      }
    }
    if (rc != SQLITE_DONE) {
      return error("quick_check", rc);
    }
    if (!problems.empty()) {
      return Status::error(StatusCode::kCorrupt, "quick_check: " + problems);
    }
  }
  if (version <= 0) {
    return Status::ok();  // a new file: no table yet (read_schema_version made sure)
  }
  // Each table as the migrations up to `version` create it: a flipped bit in the schema text that still
  // parses (a column renamed) would otherwise surface later as "no such column", taken for an I/O problem.
  std::vector<SchemaRow> canonical;
  if (!canonical_schema(canonical, version)) {
    return Status::error(StatusCode::kIoError, "build the reference schema: out of memory");
  }
  for (const SchemaRow& want : canonical) {
    Statement st(db_, "SELECT sql FROM sqlite_schema WHERE type = 'table' AND name = ?");
    st.bind(1, want.name.c_str());
    const int rc = st.prepare_rc() == SQLITE_OK ? st.step() : st.prepare_rc();
    if (rc == SQLITE_DONE) {
      return Status::error(StatusCode::kCorrupt, "table " + want.name + " is missing");
    }
    if (rc != SQLITE_ROW) {
      return error("read schema", rc);
    }
    if (st.text(0) == nullptr || want.sql != st.text(0)) {
      return Status::error(StatusCode::kCorrupt,
                           "the schema of table " + want.name + " differs from this build's");
    }
  }
  // Row checksums: SQLite verifies structure, not values. A table a later migration adds is not there yet.
  const auto scan = [&](const char* sql, const char* table, auto&& verify) -> Status {
    if (std::none_of(canonical.begin(), canonical.end(),
                     [&](const SchemaRow& row) { return row.name == table; })) {
      return Status::ok();
    }
    Statement st(db_, sql);
    return verified_rows(st, table, verify, fail_with_sqlite_error());
  };
  if (Status s = scan(kSelectPlayers, "players",
                      [](const Statement& st, std::string& what) {
                        PlayerRecord p;
                        const bool ok = read_player(st, p);
                        if (!ok) {
                          what = "id " + std::to_string(p.id);
                        }
                        return ok;
                      });
      !s.is_ok()) {
    return s;
  }
  if (Status s = scan(kSelectCases, "cases",
                      [](const Statement& st, std::string& what) {
                        CaseUpdate u;
                        const bool ok = read_case(st, u);
                        if (!ok) {
                          what = "player " + std::to_string(u.value.player) + " id " +
                                 std::to_string(u.value.id);
                        }
                        return ok;
                      });
      !s.is_ok()) {
    return s;
  }
  if (Status s = scan(kSelectGames, "games",
                      [](const Statement& st, std::string& what) {
                        StoredGame g;
                        const bool ok = read_game(st, g);
                        if (!ok) {
                          what = "id " + std::to_string(g.id);
                        }
                        return ok;
                      });
      !s.is_ok()) {
    return s;
  }
  if (Status s = scan(kSelectPsi, "psi_history",
                      [](const Statement& st, std::string& what) {
                        GameId game = 0;
                        PsiSample p;
                        const bool ok = read_psi(st, game, p);
                        if (!ok) {
                          what = "game " + std::to_string(game) + " period " + std::to_string(p.period);
                        }
                        return ok;
                      });
      !s.is_ok()) {
    return s;
  }
  if (Status s = scan(kSelectCaseLog, "case_log",
                      [](const Statement& st, std::string& what) {
                        std::int64_t seq = 0;
                        std::span<const std::byte> blob;
                        std::vector<CaseUpdate> cases;
                        std::vector<cbr::CaseId> removed;
                        const bool ok = read_log_row(st, seq, blob) && decode_case_log(blob, cases, removed);
                        if (!ok) {
                          what = "seq " + std::to_string(seq);
                        }
                        return ok;
                      });
      !s.is_ok()) {
    return s;
  }
  return scan(kSelectPaths, "paths", [](const Statement& st, std::string& what) {
    GameId game = 0;
    std::int64_t samples = 0;
    std::span<const std::byte> blob;
    const bool ok = read_path_row(st, game, samples, blob) && path_blob_well_formed(blob, samples);
    if (!ok) {
      what = "game " + std::to_string(game);
    }
    return ok;
  });
}

Status Database::copy_verified_rows_from(Database& source, std::uint64_t& rows) {
  rows = 0;
  Transaction transaction(*this, "begin salvage");
  if (!transaction.begun().is_ok()) {
    return transaction.begun();
  }
  std::vector<PathSample> decoded;
  std::vector<CaseUpdate> log_cases;
  std::vector<cbr::CaseId> log_removed;
  // Per table: a verified row is counted and inserted; a row whose checksum fails is left behind.
  const auto copy_row = [&](const SalvageTable& table, const Statement& st) -> int {
    const std::string_view name = table.name;
    if (name == "players") {
      PlayerRecord p;
      return read_player(st, p) ? (++rows, insert_player(db_, p)) : SQLITE_OK;
    }
    if (name == "cases") {
      CaseUpdate u;
      return read_case(st, u) ? (++rows, insert_cases(db_, std::span(&u, 1))) : SQLITE_OK;
    }
    if (name == "games") {
      StoredGame g;
      return read_game(st, g) ? (++rows, insert_game(db_, g)) : SQLITE_OK;
    }
    if (name == "psi_history") {
      GameId game = 0;
      PsiSample p;
      return read_psi(st, game, p) ? (++rows, insert_psi(db_, game, p)) : SQLITE_OK;
    }
    if (name == "case_log") {
      std::int64_t seq = 0;
      std::span<const std::byte> blob;
      if (!read_log_row(st, seq, blob) || !decode_case_log(blob, log_cases, log_removed)) {
        return SQLITE_OK;
      }
      ++rows;
      Statement insert(db_, "INSERT INTO case_log(seq, data, crc) VALUES(?, ?, ?)");
      insert.bind(1, seq);
      insert.bind_blob(2, blob);
      insert.bind(3, static_cast<std::int64_t>(crc_of_log(seq, blob)));
      return insert.prepare_rc() == SQLITE_OK ? insert.step() : insert.prepare_rc();
    }
    GameId game = 0;
    std::int64_t samples = 0;
    std::span<const std::byte> blob;
    if (!read_path_row(st, game, samples, blob) || !decode_path(blob, decoded)) {
      return SQLITE_OK;
    }
    ++rows;
    return insert_path(db_, game, samples, blob);
  };
  for (const SalvageTable& table : kSalvageTables) {
    if (const int rc =
            salvage_table(source.db_, table, [&](const Statement& st) { return copy_row(table, st); });
        rc != SQLITE_OK) {
      Status s = error("salvage", rc);
      rows = 0;
      return s;
    }
  }
  return transaction.commit("commit salvage");
}

}  // namespace robogame::store
