#pragma once
// Shared by the parts of the store's SQLite layer (database*.cpp), not by its users: the prepared
// statement, the row checksums and readers, the case log's codec, the inserts and the reference schema.

#include <sqlite3.h>

#include <algorithm>
#include <bit>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "hal/store/crc32c.hpp"
#include "hal/store/database.hpp"

namespace robogame::store::detail {

// Schema migrations (database_schema.cpp): entry i brings the file from version i to i + 1.
extern const char* const kMigrations[kSchemaVersion];

// A prepared statement that finalizes itself.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) { rc_ = sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr); }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  int prepare_rc() const { return rc_; }
  void bind(int index, std::int64_t v) { sqlite3_bind_int64(stmt_, index, v); }
  void bind(int index, double v) { sqlite3_bind_double(stmt_, index, v); }
  void bind_bits(int index, float v) { sqlite3_bind_int(stmt_, index, std::bit_cast<std::int32_t>(v)); }
  void bind(int index, const char* text) { sqlite3_bind_text(stmt_, index, text, -1, SQLITE_TRANSIENT); }
  void bind_blob(int index, std::span<const std::byte> blob) {
    sqlite3_bind_blob(stmt_, index, blob.data(), static_cast<int>(blob.size()), SQLITE_TRANSIENT);
  }
  int step() { return sqlite3_step(stmt_); }
  void reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  std::int64_t i64(int col) const { return sqlite3_column_int64(stmt_, col); }
  float f32(int col) const { return static_cast<float>(sqlite3_column_double(stmt_, col)); }
  float bits_f32(int col) const {
    return std::bit_cast<float>(
        static_cast<std::uint32_t>(static_cast<std::int32_t>(sqlite3_column_int64(stmt_, col))));
  }
  const char* text(int col) const { return reinterpret_cast<const char*>(sqlite3_column_text(stmt_, col)); }
  std::span<const std::byte> blob(int col) const {
    const void* p = sqlite3_column_blob(stmt_, col);
    const int n = sqlite3_column_bytes(stmt_, col);
    return {static_cast<const std::byte*>(p), static_cast<std::size_t>(n)};
  }

 private:
  sqlite3_stmt* stmt_ = nullptr;
  int rc_ = SQLITE_OK;
};

// Steps through the rows of `st` and hands each to `row(st, what)`, which returns false, naming the row in
// `what`, when its checksum does not match. `fail(what, rc)` turns a SQLite code into a Status. Returns ok,
// kCorrupt "TABLE row WHAT: checksum mismatch", or fail's error.
template <typename Row, typename Fail>
Status verified_rows(Statement& st, const char* table, Row&& row, Fail&& fail) {
  if (st.prepare_rc() != SQLITE_OK) {
    return fail(table, st.prepare_rc());
  }
  int rc = SQLITE_ROW;
  while ((rc = st.step()) == SQLITE_ROW) {
    std::string what;
    if (!row(st, what)) {
      return Status::error(StatusCode::kCorrupt, std::string(table) + " row " + what + ": checksum mismatch");
    }
  }
  return rc == SQLITE_DONE ? Status::ok() : fail(table, rc);
}

inline std::uint32_t crc_of(const PlayerRecord& p) {
  return RowChecksum()
      .add_u64(p.id)
      .add_bytes(std::as_bytes(std::span(p.name, std::strlen(p.name))))
      .add_i64(p.created_wall_ns)
      .value();
}
inline std::uint32_t crc_of(const CaseUpdate& u) {
  const cbr::Case& c = u.value;
  return RowChecksum()
      .add_u64(c.player)
      .add_u64(c.id)
      .add_f32(c.x)
      .add_f32(c.y)
      .add_f32(c.heading)
      .add_f32(c.psi)
      .add_u64(c.visits)
      .add_i64(c.updated_ns)
      .add_i64(u.wall_ns)
      .value();
}
inline std::uint32_t crc_of(const StoredGame& g) {
  return RowChecksum()
      .add_u64(g.id)
      .add_u64(g.player)
      .add_i64(g.start_wall_ns)
      .add_i64(g.end_wall_ns)
      .add_i64(g.duration_ns)
      .add_u64(static_cast<std::uint64_t>(g.result))
      .add_u64(g.evaluation_periods)
      .add_f32(g.psi_start)
      .add_f32(g.psi_end)
      .value();
}
inline std::uint32_t crc_of(GameId game, const PsiSample& s) {
  return RowChecksum().add_u64(game).add_u64(s.period).add_i64(s.t_ms).add_f32(s.psi).value();
}
inline std::uint32_t crc_of_path(GameId game, std::int64_t samples, std::span<const std::byte> blob) {
  return RowChecksum().add_u64(game).add_i64(samples).add_bytes(blob).value();
}

// Row readers: fill the record from the current row and return whether its checksum matches.
inline bool read_player(const Statement& st, PlayerRecord& p) {
  p = PlayerRecord{};
  p.id = static_cast<cbr::PlayerId>(st.i64(0));
  const char* name = st.text(1);
  std::snprintf(p.name, sizeof p.name, "%s", name != nullptr ? name : "");
  p.created_wall_ns = st.i64(2);
  return static_cast<std::uint32_t>(st.i64(3)) == crc_of(p);
}
inline constexpr const char* kSelectPlayers =
    "SELECT id, name, created_wall_ns, crc FROM players ORDER BY id";

inline bool read_case(const Statement& st, CaseUpdate& u) {
  cbr::Case& c = u.value;
  c.player = static_cast<cbr::PlayerId>(st.i64(0));
  c.id = static_cast<cbr::CaseId>(st.i64(1));
  c.x = st.bits_f32(2);
  c.y = st.bits_f32(3);
  c.heading = st.bits_f32(4);
  c.psi = st.bits_f32(5);
  c.visits = static_cast<std::uint32_t>(st.i64(6));
  c.updated_ns = st.i64(7);
  u.wall_ns = st.i64(8);
  return static_cast<std::uint32_t>(st.i64(9)) == crc_of(u);
}
inline constexpr const char* kSelectCases =
    "SELECT player, id, x_bits, y_bits, heading_bits, psi_bits, visits, updated_ns, updated_wall_ns, crc"
    " FROM cases";

inline bool read_game(const Statement& st, StoredGame& g) {
  g.id = static_cast<GameId>(st.i64(0));
  g.player = static_cast<cbr::PlayerId>(st.i64(1));
  g.start_wall_ns = st.i64(2);
  g.end_wall_ns = st.i64(3);
  g.duration_ns = st.i64(4);
  const bool known = parse_game_result(st.text(5), g.result);
  g.evaluation_periods = static_cast<std::uint32_t>(st.i64(6));
  g.psi_start = st.f32(7);
  g.psi_end = st.f32(8);
  return known && static_cast<std::uint32_t>(st.i64(9)) == crc_of(g);
}
inline constexpr const char* kSelectGames =
    "SELECT id, player, start_wall_ns, end_wall_ns, duration_ns, result, evaluation_periods, psi_start,"
    " psi_end, crc FROM games";

inline bool read_psi(const Statement& st, GameId& game, PsiSample& s) {
  game = static_cast<GameId>(st.i64(0));
  s.period = static_cast<std::uint32_t>(st.i64(1));
  s.t_ms = static_cast<std::int32_t>(st.i64(2));
  s.psi = st.f32(3);
  return static_cast<std::uint32_t>(st.i64(4)) == crc_of(game, s);
}
inline constexpr const char* kSelectPsi = "SELECT game, period, t_ms, psi, crc FROM psi_history";

inline bool read_path_row(const Statement& st, GameId& game, std::int64_t& samples,
                          std::span<const std::byte>& blob) {
  game = static_cast<GameId>(st.i64(0));
  samples = st.i64(1);
  blob = st.blob(2);
  return static_cast<std::uint32_t>(st.i64(3)) == crc_of_path(game, samples, blob);
}
inline constexpr const char* kSelectPaths = "SELECT game, samples, data, crc FROM paths";

// ---- The case log (database_case_log.cpp) ----
// Encodes one period's changes as a case log blob.
void encode_case_log(std::span<const CaseUpdate> cases, std::span<const cbr::CaseId> removed,
                     std::vector<std::byte>& out);
// Decodes a case log blob. Returns false (outputs empty) when its framing is wrong.
bool decode_case_log(std::span<const std::byte> blob, std::vector<CaseUpdate>& cases,
                     std::vector<cbr::CaseId>& removed);
std::uint32_t crc_of_log(std::int64_t seq, std::span<const std::byte> blob);
// Fills seq and blob from the current row of kSelectCaseLog. Returns whether its checksum matches.
bool read_log_row(const Statement& st, std::int64_t& seq, std::span<const std::byte>& blob);
inline constexpr const char* kSelectCaseLog = "SELECT seq, data, crc FROM case_log ORDER BY seq";

// A case base being assembled: cases by (player, id), the table's key. A removal names only the id (the case
// base exports it so; ids are unique within a base, which holds every player's cases) and removes that id
// for every player; `removed_ids()` keeps every id removed, for the fold's deletions.
class CaseState {
 public:
  void upsert(const CaseUpdate& u) { by_key_[{u.value.id, u.value.player}] = u; }
  void remove(cbr::CaseId id) {
    by_key_.erase(by_key_.lower_bound({id, 0}), by_key_.upper_bound({id, UINT32_MAX}));
    removed_ids_.push_back(id);
  }
  // Applies one log row: its removals, then its updates. Returns false for a malformed blob.
  bool apply(std::span<const std::byte> blob) {
    if (!decode_case_log(blob, cases_, removed_)) {
      return false;
    }
    for (const cbr::CaseId id : removed_) {
      remove(id);
    }
    for (const CaseUpdate& u : cases_) {
      upsert(u);
    }
    return true;
  }
  // Every case, ordered by (player, id).
  std::vector<CaseUpdate> sorted() const {
    std::vector<CaseUpdate> out;
    out.reserve(by_key_.size());
    for (const auto& [key, u] : by_key_) {
      out.push_back(u);
    }
    std::sort(out.begin(), out.end(), [](const CaseUpdate& a, const CaseUpdate& b) {
      return a.value.player != b.value.player ? a.value.player < b.value.player : a.value.id < b.value.id;
    });
    return out;
  }
  const std::vector<cbr::CaseId>& removed_ids() const { return removed_ids_; }

 private:
  std::map<std::pair<cbr::CaseId, cbr::PlayerId>, CaseUpdate> by_key_;
  std::vector<cbr::CaseId> removed_ids_;
  std::vector<CaseUpdate> cases_;
  std::vector<cbr::CaseId> removed_;
};

// Applies every case log row, in order, to `state`. Returns SQLITE_DONE, SQLite's code, or SQLITE_CORRUPT
// with `bad_seq` for a row whose checksum or framing is wrong.
int apply_case_log(sqlite3* db, CaseState& state, std::int64_t& bad_seq);

// ---- Inserts (database_writes.cpp): each returns SQLITE_DONE or SQLite's code ----
int insert_player(sqlite3* db, const PlayerRecord& p);
int insert_game(sqlite3* db, const StoredGame& g);
int insert_cases(sqlite3* db, std::span<const CaseUpdate> cases);
// Deletes the cases with these ids, whoever's they are, in one pass over the table.
int delete_cases(sqlite3* db, std::span<const cbr::CaseId> ids);
// Appends one row to the case log with the next sequence number.
int append_case_log(sqlite3* db, std::span<const std::byte> blob);
// Runs a count(*) query into `n`.
int count_rows(sqlite3* db, const char* sql, std::int64_t& n);
int insert_psi(sqlite3* db, GameId game, const PsiSample& s);
int insert_path(sqlite3* db, GameId game, std::int64_t samples, std::span<const std::byte> blob);

// ---- The reference schema (database_schema.cpp) ----
// The tables as this build creates them (name, root page, CREATE statement), from an in-memory database
// built by the migrations up to schema `version`. Returns false when SQLite cannot build it (out of memory)
// or `version` has no table.
struct SchemaRow {
  std::string name;
  std::int64_t rootpage = 0;
  std::string sql;
};
bool canonical_schema(std::vector<SchemaRow>& out, std::int64_t version = kSchemaVersion);

// ---- Salvage (database_check.cpp) ----
// Opens a scratch copy (`scratch`, with its -wal) of the moved-aside file `damaged` for salvage, with the
// schema rows of the store's tables put back. Returns the handle, or nullptr when nothing can be opened.
sqlite3* open_salvage_copy(const std::string& damaged, const std::string& scratch);
// Removes the scratch copy and its companions. Never fails.
void remove_salvage_copy(const std::string& scratch);

}  // namespace robogame::store::detail
