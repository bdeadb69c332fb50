// The schema: its migrations, the reference schema built from them, and migrating a file.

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

namespace robogame::store {
namespace detail {

// Schema migrations: entry i brings the file from version i to i + 1. Never edit a released entry; append.
const char* const kMigrations[] = {
    // 0 -> 1
    "CREATE TABLE players(id INTEGER PRIMARY KEY, name TEXT NOT NULL, created_wall_ns INTEGER NOT NULL,"
    " crc INTEGER NOT NULL);"
    // The float fields of a case are stored as their IEEE-754 bit patterns (signed 32-bit INTEGER): they
    // reload
    // bit-exactly and take 4 bytes instead of a REAL's 8, which matters for the bytes written per period.
    "CREATE TABLE cases(player INTEGER NOT NULL, id INTEGER NOT NULL, x_bits INTEGER NOT NULL,"
    " y_bits INTEGER NOT NULL, heading_bits INTEGER NOT NULL, psi_bits INTEGER NOT NULL,"
    " visits INTEGER NOT NULL, updated_ns INTEGER NOT NULL,"
    " updated_wall_ns INTEGER NOT NULL, crc INTEGER NOT NULL, PRIMARY KEY(player, id)) WITHOUT ROWID;"
    "CREATE TABLE games(id INTEGER PRIMARY KEY, player INTEGER NOT NULL, start_wall_ns INTEGER NOT NULL,"
    " end_wall_ns INTEGER NOT NULL, duration_ns INTEGER NOT NULL, result TEXT NOT NULL,"
    " evaluation_periods INTEGER NOT NULL, psi_start REAL NOT NULL, psi_end REAL NOT NULL,"
    " crc INTEGER NOT NULL);"
    "CREATE TABLE psi_history(game INTEGER NOT NULL, period INTEGER NOT NULL, t_ms INTEGER NOT NULL,"
    " psi REAL NOT NULL, crc INTEGER NOT NULL, PRIMARY KEY(game, period)) WITHOUT ROWID;"
    "CREATE TABLE paths(game INTEGER PRIMARY KEY, samples INTEGER NOT NULL, data BLOB NOT NULL,"
    " crc INTEGER NOT NULL);",
    // 1 -> 2: the case log (docs/storage.md, "The case log"): one row per period with its case updates and
    // removals, folded into `cases` now and then.
    "CREATE TABLE case_log(seq INTEGER PRIMARY KEY, data BLOB NOT NULL, crc INTEGER NOT NULL);",
};
static_assert(std::size(kMigrations) == kSchemaVersion, "one migration per schema version");

bool canonical_schema(std::vector<SchemaRow>& out, std::int64_t version) {
  out.clear();
  sqlite3* mem = nullptr;
  bool ok =
      sqlite3_open_v2(":memory:", &mem, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) == SQLITE_OK;
  for (std::int64_t v = 0; v < std::min<std::int64_t>(version, kSchemaVersion); ++v) {
    ok = ok && sqlite3_exec(mem, kMigrations[v], nullptr, nullptr, nullptr) == SQLITE_OK;
  }
  if (ok) {
    Statement st(mem, "SELECT name, rootpage, sql FROM sqlite_schema WHERE type = 'table' ORDER BY rootpage");
    while (st.prepare_rc() == SQLITE_OK && st.step() == SQLITE_ROW) {
      out.push_back(
          {st.text(0) != nullptr ? st.text(0) : "", st.i64(1), st.text(2) != nullptr ? st.text(2) : ""});
    }
  }
  sqlite3_close_v2(mem);
  return ok && !out.empty();
}

}  // namespace detail

using namespace detail;

Status Database::read_schema_version(std::int64_t& version) {
  version = 0;
  std::int64_t tables = 0;
  {
    Statement st(db_, "PRAGMA user_version");
    const int rc = st.prepare_rc() == SQLITE_OK ? st.step() : st.prepare_rc();
    if (rc != SQLITE_ROW) {
      return error("read schema version", rc);
    }
    version = st.i64(0);
  }
  {
    Statement st(db_, "SELECT count(*) FROM sqlite_schema");
    const int rc = st.prepare_rc() == SQLITE_OK ? st.step() : st.prepare_rc();
    if (rc != SQLITE_ROW) {
      return error("read schema", rc);
    }
    tables = st.i64(0);
  }
  if (version > kSchemaVersion) {
    return Status::error(StatusCode::kUnsupported,
                         "schema version " + std::to_string(version) + " is newer than this build's " +
                             std::to_string(kSchemaVersion) + "; file left untouched");
  }
  if (version < 0 || (version == 0 && tables > 0)) {
    return Status::error(StatusCode::kCorrupt, "schema version " + std::to_string(version) + " with " +
                                                   std::to_string(tables) + " tables present");
  }
  return Status::ok();
}

Status Database::migrate(std::int64_t version) {
  if (version == kSchemaVersion) {
    return Status::ok();
  }
  Transaction transaction(*this, "begin migration");
  if (!transaction.begun().is_ok()) {
    return transaction.begun();
  }
  for (auto v = version; v < kSchemaVersion; ++v) {
    if (Status s = exec(kMigrations[v], "migrate schema"); !s.is_ok()) {
      return s;
    }
  }
  const std::string set_version = "PRAGMA user_version=" + std::to_string(kSchemaVersion);
  if (Status s = exec(set_version.c_str(), "set schema version"); !s.is_ok()) {
    return s;
  }
  return transaction.commit("commit migration");
}

}  // namespace robogame::store
