#include "hal/store/database.hpp"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <string_view>
#include <utility>

#include "hal/store/crc32c.hpp"
#include "hal/store/io_vfs.hpp"
#include "hal/store/path_codec.hpp"

namespace robogame::store {

const char* status_code_name(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return "ok";
    case StatusCode::kIoError:
      return "io-error";
    case StatusCode::kCorrupt:
      return "corrupt";
    case StatusCode::kUnsupported:
      return "unsupported";
    case StatusCode::kInvalid:
      return "invalid";
    case StatusCode::kBusy:
      return "busy";
    case StatusCode::kDisabled:
      return "disabled";
  }
  return "unknown";
}

const char* game_result_name(GameResult result) {
  switch (result) {
    case GameResult::kRunning:
      return "running";
    case GameResult::kPositive:
      return "positive";
    case GameResult::kNegative:
      return "negative";
    case GameResult::kAbandoned:
      return "abandoned";
  }
  return "unknown";
}

bool parse_game_result(const char* text, GameResult& out) {
  for (GameResult r :
       {GameResult::kRunning, GameResult::kPositive, GameResult::kNegative, GameResult::kAbandoned}) {
    if (text != nullptr && std::strcmp(text, game_result_name(r)) == 0) {
      out = r;
      return true;
    }
  }
  return false;
}

namespace {

// Schema migrations: entry i brings the file from version i to i + 1. Never edit a released entry; append.
constexpr const char* kMigrations[] = {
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

std::uint32_t crc_of(const PlayerRecord& p) {
  return RowChecksum()
      .add_u64(p.id)
      .add_bytes(std::as_bytes(std::span(p.name, std::strlen(p.name))))
      .add_i64(p.created_wall_ns)
      .value();
}
std::uint32_t crc_of(const CaseUpdate& u) {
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
std::uint32_t crc_of(const StoredGame& g) {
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
std::uint32_t crc_of(GameId game, const PsiSample& s) {
  return RowChecksum().add_u64(game).add_u64(s.period).add_i64(s.t_ms).add_f32(s.psi).value();
}
std::uint32_t crc_of_path(GameId game, std::int64_t samples, std::span<const std::byte> blob) {
  return RowChecksum().add_u64(game).add_i64(samples).add_bytes(blob).value();
}

// Row readers: fill the record from the current row and return whether its checksum matches.
bool read_player(const Statement& st, PlayerRecord& p) {
  p = PlayerRecord{};
  p.id = static_cast<cbr::PlayerId>(st.i64(0));
  const char* name = st.text(1);
  std::snprintf(p.name, sizeof p.name, "%s", name != nullptr ? name : "");
  p.created_wall_ns = st.i64(2);
  return static_cast<std::uint32_t>(st.i64(3)) == crc_of(p);
}
constexpr const char* kSelectPlayers = "SELECT id, name, created_wall_ns, crc FROM players ORDER BY id";

bool read_case(const Statement& st, CaseUpdate& u) {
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
constexpr const char* kSelectCases =
    "SELECT player, id, x_bits, y_bits, heading_bits, psi_bits, visits, updated_ns, updated_wall_ns, crc"
    " FROM cases";

bool read_game(const Statement& st, StoredGame& g) {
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
constexpr const char* kSelectGames =
    "SELECT id, player, start_wall_ns, end_wall_ns, duration_ns, result, evaluation_periods, psi_start,"
    " psi_end, crc FROM games";

bool read_psi(const Statement& st, GameId& game, PsiSample& s) {
  game = static_cast<GameId>(st.i64(0));
  s.period = static_cast<std::uint32_t>(st.i64(1));
  s.t_ms = static_cast<std::int32_t>(st.i64(2));
  s.psi = st.f32(3);
  return static_cast<std::uint32_t>(st.i64(4)) == crc_of(game, s);
}
constexpr const char* kSelectPsi = "SELECT game, period, t_ms, psi, crc FROM psi_history";

bool read_path_row(const Statement& st, GameId& game, std::int64_t& samples,
                   std::span<const std::byte>& blob) {
  game = static_cast<GameId>(st.i64(0));
  samples = st.i64(1);
  blob = st.blob(2);
  return static_cast<std::uint32_t>(st.i64(3)) == crc_of_path(game, samples, blob);
}
constexpr const char* kSelectPaths = "SELECT game, samples, data, crc FROM paths";

// ---- The case log's blob: u32 updates, u32 removals, then per update id, player, x, y, heading, psi (bit
// patterns), visits (u32 each), updated_ns, wall_ns (i64 each), then per removal the id (u32); little-endian.
constexpr std::size_t kLogHeaderBytes = 8;
constexpr std::size_t kLogUpdateBytes = 7 * 4 + 2 * 8;
constexpr std::size_t kLogRemovalBytes = 4;

void put_u32(std::vector<std::byte>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) {
    out.push_back(static_cast<std::byte>((v >> (8 * i)) & 0xFFU));
  }
}
void put_u64(std::vector<std::byte>& out, std::uint64_t v) {
  put_u32(out, static_cast<std::uint32_t>(v & 0xFFFFFFFFU));
  put_u32(out, static_cast<std::uint32_t>(v >> 32));
}
std::uint32_t get_u32(const std::byte* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) {
    v = (v << 8) | static_cast<std::uint32_t>(p[i]);
  }
  return v;
}
std::uint64_t get_u64(const std::byte* p) {
  return static_cast<std::uint64_t>(get_u32(p)) | (static_cast<std::uint64_t>(get_u32(p + 4)) << 32);
}

void encode_case_log(std::span<const CaseUpdate> cases, std::span<const cbr::CaseId> removed,
                     std::vector<std::byte>& out) {
  out.clear();
  out.reserve(kLogHeaderBytes + cases.size() * kLogUpdateBytes + removed.size() * kLogRemovalBytes);
  put_u32(out, static_cast<std::uint32_t>(cases.size()));
  put_u32(out, static_cast<std::uint32_t>(removed.size()));
  for (const CaseUpdate& u : cases) {
    const cbr::Case& c = u.value;
    put_u32(out, c.id);
    put_u32(out, c.player);
    for (const float f : {c.x, c.y, c.heading, c.psi}) {
      put_u32(out, std::bit_cast<std::uint32_t>(f));
    }
    put_u32(out, c.visits);
    put_u64(out, static_cast<std::uint64_t>(c.updated_ns));
    put_u64(out, static_cast<std::uint64_t>(u.wall_ns));
  }
  for (const cbr::CaseId id : removed) {
    put_u32(out, id);
  }
}

// Decodes a case log blob. Returns false (outputs empty) when its framing is wrong.
bool decode_case_log(std::span<const std::byte> blob, std::vector<CaseUpdate>& cases,
                     std::vector<cbr::CaseId>& removed) {
  cases.clear();
  removed.clear();
  if (blob.size() < kLogHeaderBytes) {
    return false;
  }
  const std::uint64_t n = get_u32(blob.data());
  const std::uint64_t r = get_u32(blob.data() + 4);
  if (blob.size() != kLogHeaderBytes + n * kLogUpdateBytes + r * kLogRemovalBytes) {
    return false;
  }
  const std::byte* p = blob.data() + kLogHeaderBytes;
  for (std::uint64_t i = 0; i < n; ++i, p += kLogUpdateBytes) {
    CaseUpdate u;
    u.value.id = get_u32(p);
    u.value.player = get_u32(p + 4);
    u.value.x = std::bit_cast<float>(get_u32(p + 8));
    u.value.y = std::bit_cast<float>(get_u32(p + 12));
    u.value.heading = std::bit_cast<float>(get_u32(p + 16));
    u.value.psi = std::bit_cast<float>(get_u32(p + 20));
    u.value.visits = get_u32(p + 24);
    u.value.updated_ns = static_cast<std::int64_t>(get_u64(p + 28));
    u.wall_ns = static_cast<std::int64_t>(get_u64(p + 36));
    cases.push_back(u);
  }
  for (std::uint64_t i = 0; i < r; ++i, p += kLogRemovalBytes) {
    removed.push_back(get_u32(p));
  }
  return true;
}

std::uint32_t crc_of_log(std::int64_t seq, std::span<const std::byte> blob) {
  return RowChecksum().add_i64(seq).add_bytes(blob).value();
}
bool read_log_row(const Statement& st, std::int64_t& seq, std::span<const std::byte>& blob) {
  seq = st.i64(0);
  blob = st.blob(1);
  return static_cast<std::uint32_t>(st.i64(2)) == crc_of_log(seq, blob);
}
constexpr const char* kSelectCaseLog = "SELECT seq, data, crc FROM case_log ORDER BY seq";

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
int apply_case_log(sqlite3* db, CaseState& state, std::int64_t& bad_seq) {
  Statement st(db, kSelectCaseLog);
  if (st.prepare_rc() != SQLITE_OK) {
    return st.prepare_rc();
  }
  int rc = SQLITE_ROW;
  while ((rc = st.step()) == SQLITE_ROW) {
    std::span<const std::byte> blob;
    if (!read_log_row(st, bad_seq, blob) || !state.apply(blob)) {
      return SQLITE_CORRUPT;
    }
  }
  return rc;
}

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

// The tables as this build creates them (name, root page, CREATE statement), from an in-memory database
// built by the migrations. Returns false when SQLite cannot build it (out of memory).
struct SchemaRow {
  std::string name;
  std::int64_t rootpage = 0;
  std::string sql;
};
bool canonical_schema(std::vector<SchemaRow>& out) {
  out.clear();
  sqlite3* mem = nullptr;
  bool ok =
      sqlite3_open_v2(":memory:", &mem, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) == SQLITE_OK;
  for (const char* migration : kMigrations) {
    ok = ok && sqlite3_exec(mem, migration, nullptr, nullptr, nullptr) == SQLITE_OK;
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

std::string utc_stamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y%m%dT%H%M%SZ", &tm);
  return buffer;
}

bool file_exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

bool file_is_empty_or_missing(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) != 0 || st.st_size == 0;
}

std::string directory_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) {
    return ".";
  }
  return slash == 0 ? "/" : path.substr(0, slash);
}

// Makes the renames in a directory durable. Returns 0 or the errno.
int sync_directory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    return errno;
  }
  const int rc = ::fsync(fd) == 0 ? 0 : errno;
  ::close(fd);
  return rc;
}

// Renames PATH (and PATH-wal) to PATH.corrupt-STAMP[-n] and removes PATH-shm. Returns ok with `moved_to`.
Status move_aside(const DatabaseParams& params, std::string& moved_to) {
  const RenameFunction do_rename = params.rename != nullptr ? params.rename : ::rename;
  const std::string base = params.path + ".corrupt-" + utc_stamp();
  moved_to = base;
  for (int n = 2; file_exists(moved_to) && n < 1000; ++n) {
    moved_to = base + "-" + std::to_string(n);
  }
  if (do_rename(params.path.c_str(), moved_to.c_str()) != 0) {
    const int e = errno;
    return Status::error(StatusCode::kIoError, "cannot move " + params.path + " aside to " + moved_to + ": " +
                                                   std::strerror(e) + " (errno " + std::to_string(e) + ")");
  }
  const std::string wal = params.path + "-wal";
  if (file_exists(wal) && do_rename(wal.c_str(), (moved_to + "-wal").c_str()) != 0) {
    // A WAL left beside a fresh file would be replayed into it: it must go, even if only by deletion.
    const int e = errno;
    spdlog::error("store: cannot rename {} aside ({}); deleting it", wal, std::strerror(e));
    if (::unlink(wal.c_str()) != 0 && errno != ENOENT) {
      return Status::error(StatusCode::kIoError, "cannot remove " + wal + ": " + std::strerror(errno));
    }
  }
  ::unlink((params.path + "-shm").c_str());
  ::unlink(IoVfs::wal_index_path(params.path).c_str());  // a stale index must not meet the fresh file
  if (const int e = sync_directory(directory_of(params.path)); e != 0) {
    spdlog::warn("store: fsync of directory {} failed: {}", directory_of(params.path), std::strerror(e));
  }
  return Status::ok();
}

// The writer lock: an exclusive flock on PATH.lock. A lock file of its own rather than a flock on the
// database: closing any descriptor of the database file would drop the POSIX locks SQLite holds on it.
// Returns ok with `fd` set (the caller closes it to unlock), kBusy when another process holds it, or
// kIoError.
Status lock_writer(const std::string& path, int& fd) {
  const std::string lock_path = path + ".lock";
  fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int e = errno;
    return Status::error(StatusCode::kIoError, "cannot open lock file " + lock_path + ": " +
                                                   std::strerror(e) + " (errno " + std::to_string(e) + ")");
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    ::close(fd);
    fd = -1;
    if (e == EWOULDBLOCK) {
      return Status::error(StatusCode::kBusy,
                           path + " is open for writing in another process (" + lock_path + " is locked)");
    }
    return Status::error(StatusCode::kIoError, "cannot lock " + lock_path + ": " + std::strerror(e) +
                                                   " (errno " + std::to_string(e) + ")");
  }
  return Status::ok();
}

}  // namespace

void register_vfs() {
  IoVfs::counting();
  IoVfs::fault();
}

Database::~Database() {
  sqlite3_close_v2(db_);
  if (lock_fd_ >= 0) {
    ::close(lock_fd_);  // after the connection: the next writer finds everything committed or rolled back
  }
}

Status Database::error(const char* what, int rc) {
  std::string message = what;
  message += ": ";
  message += db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
  message += " (SQLite code " + std::to_string(rc);
  int sys = db_ != nullptr ? sqlite3_system_errno(db_) : 0;
  if (sys == 0) {
    sys = IoVfs::last_errno();  // SQLite keeps no errno for SQLITE_FULL
  }
  if (sys != 0 &&
      ((rc & 0xFF) == SQLITE_IOERR || (rc & 0xFF) == SQLITE_FULL || (rc & 0xFF) == SQLITE_CANTOPEN)) {
    message += ", errno " + std::to_string(sys) + " " + std::strerror(sys);
  }
  message += ")";
  StatusCode code = StatusCode::kIoError;
  switch (rc & 0xFF) {
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB:
      code = StatusCode::kCorrupt;
      break;
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      code = StatusCode::kBusy;
      break;
    default:
      break;
  }
  return Status::error(code, std::move(message));
}

std::function<Status(const char*, int)> Database::fail_with_sqlite_error() {
  return [this](const char* what, int rc) { return error(what, rc); };
}

Status Database::exec(const char* sql, const char* what) {
  const int rc = sqlite3_exec(db_, sql, nullptr, nullptr, nullptr);
  return rc == SQLITE_OK ? Status::ok() : error(what, rc);
}

Database::Transaction::Transaction(Database& db, const char* what) : db_(db) {
  IoVfs::clear_last_errno();
  begun_ = db_.exec("BEGIN IMMEDIATE", what);
  open_ = begun_.is_ok();
}

Database::Transaction::~Transaction() {
  if (open_) {
    db_.rollback();
  }
}

Status Database::Transaction::commit(const char* what) {
  open_ = false;  // a failed COMMIT is rolled back by Database::commit
  return db_.commit(what);
}

Status Database::commit(const char* what) {
  const int rc = sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK) {
    Status s = error(what, rc);
    rollback();
    return s;
  }
  return Status::ok();
}

void Database::rollback() {
  if (sqlite3_get_autocommit(db_) == 0) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
}

Status Database::configure(const DatabaseParams& params) {
  case_log_fold_rows_ = std::max(params.case_log_fold_rows, 1);
  sqlite3_extended_result_codes(db_, 1);
  sqlite3_busy_timeout(db_, params.busy_timeout_ms);
  // Must precede the first access in WAL mode so that no -shm file is ever mapped.
  if (params.exclusive_locking) {
    if (Status s = exec("PRAGMA locking_mode=EXCLUSIVE", "set exclusive locking"); !s.is_ok()) {
      return s;
    }
  }
  // page_size only takes effect before the first table is created, i.e. on a new file.
  const std::string page_size = "PRAGMA page_size=" + std::to_string(params.page_size);
  if (Status s = exec(page_size.c_str(), "set page size"); !s.is_ok()) {
    return s;
  }
  {
    Statement st(db_, "PRAGMA journal_mode=WAL");
    if (st.prepare_rc() != SQLITE_OK) {
      return error("set WAL mode", st.prepare_rc());
    }
    const int rc = st.step();
    if (rc != SQLITE_ROW) {
      return error("set WAL mode", rc);
    }
    if (std::string_view(st.text(0) != nullptr ? st.text(0) : "") != "wal") {
      return Status::error(StatusCode::kIoError, "set WAL mode: SQLite kept journal mode '" +
                                                     std::string(st.text(0) ? st.text(0) : "") + "'");
    }
  }
  const std::string checkpoint =
      "PRAGMA wal_autocheckpoint=" + std::to_string(params.wal_autocheckpoint_pages);
  if (Status s = exec(checkpoint.c_str(), "set checkpoint interval"); !s.is_ok()) {
    return s;
  }
  if (Status s = exec("PRAGMA synchronous=FULL", "set synchronous=FULL"); !s.is_ok()) {
    return s;
  }
  return exec("PRAGMA cell_size_check=ON", "enable cell size checks");
}

Status Database::migrate(OpenReport& report) {
  std::int64_t version = 0;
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
  report.schema_version_found = static_cast<int>(version);
  if (version > kSchemaVersion) {
    return Status::error(StatusCode::kUnsupported,
                         "schema version " + std::to_string(version) + " is newer than this build's " +
                             std::to_string(kSchemaVersion) + "; file left untouched");
  }
  if (version < 0 || (version == 0 && tables > 0)) {
    return Status::error(StatusCode::kCorrupt, "schema version " + std::to_string(version) + " with " +
                                                   std::to_string(tables) + " tables present");
  }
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

namespace {

// Opens and configures one file; used by open() twice (the file, then a fresh one after moving it aside).
Status open_handle(const DatabaseParams& params, sqlite3*& db) {
  const char* vfs = params.vfs.empty() ? nullptr : params.vfs.c_str();
  const int rc = sqlite3_open_v2(params.path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, vfs);
  if (rc != SQLITE_OK) {
    std::string message =
        "open " + params.path + ": " + (db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc));
    sqlite3_close_v2(db);
    db = nullptr;
    return Status::error(StatusCode::kIoError, message);
  }
  return Status::ok();
}

// SQLite opens a file it may not write read-only without a word, and every commit then fails with "attempt
// to write a readonly database". Returns the refusal, naming who we are and whose the file is.
Status read_only_error(const std::string& path) {
  struct stat st {};
  std::string owner = "unknown owner";
  if (::stat(path.c_str(), &st) == 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    owner = "owner uid " + std::to_string(st.st_uid) + " gid " + std::to_string(st.st_gid) + ", mode " + mode;
  }
  return Status::error(StatusCode::kIoError,
                       path + " is read-only for this process (uid " + std::to_string(::geteuid()) +
                           ", gid " + std::to_string(::getegid()) + "; the file: " + owner +
                           "): no game could be stored; give the file to the service's user or make it "
                           "writable");
}

}  // namespace

Status Database::open(const DatabaseParams& params, std::unique_ptr<Database>& out, OpenReport& report) {
  out.reset();
  report = OpenReport{};
  register_vfs();
  if (!params.vfs.empty() && sqlite3_vfs_find(params.vfs.c_str()) == nullptr) {
    return Status::error(StatusCode::kInvalid, "unknown SQLite VFS '" + params.vfs + "'");
  }
  int lock_fd = -1;
  if (Status s = lock_writer(params.path, lock_fd); !s.is_ok()) {
    spdlog::error("store: cannot use {}: {}", params.path, s.message);
    return s;
  }
  // Hands the writer lock to the Database that open() returns, or releases it on failure.
  const auto finish = [&](std::unique_ptr<Database> db, Status status) {
    if (status.is_ok() && db != nullptr) {
      db->lock_fd_ = lock_fd;
      out = std::move(db);
    } else {
      db.reset();
      ::close(lock_fd);
    }
    return status;
  };
  const auto attempt = [&](std::unique_ptr<Database>& db) -> Status {
    report.created = file_is_empty_or_missing(params.path);
    sqlite3* handle = nullptr;
    if (Status s = open_handle(params, handle); !s.is_ok()) {
      return s;
    }
    db.reset(new Database(handle));
    if (sqlite3_db_readonly(handle, "main") == 1) {
      return read_only_error(params.path);
    }
    if (Status s = db->configure(params); !s.is_ok()) {
      return s;
    }
    if (Status s = db->migrate(report); !s.is_ok()) {
      return s;
    }
    if (Status s = db->check(); !s.is_ok()) {
      return s;
    }
    std::vector<GameId> running;
    if (Status s = db->running_games(running); !s.is_ok()) {
      return s;
    }
    Status marked = db->mark_games_abandoned(running, report.games_marked_abandoned);
    if (!marked.is_ok() && marked.code != StatusCode::kCorrupt) {
      // The file is sound and was read; only this write failed (a full disk, EIO): the games stay running
      // in the file, and the store marks them with its first commit that gets through.
      spdlog::error(
          "store: {}: {}; the file is kept, and {} interrupted game(s) will be marked abandoned "
          "with the next commit that succeeds",
          params.path, marked.message, running.size());
      report.games_to_mark_abandoned = std::move(running);
      return Status::ok();
    }
    return marked;
  };

  if (file_exists(params.path) && file_is_empty_or_missing(params.path)) {
    report.was_empty_file = true;
    spdlog::warn(
        "store: {} exists but is empty (0 bytes): starting a new database in it; whatever it held "
        "was gone before this start",
        params.path);
  }
  std::unique_ptr<Database> db;
  Status first = attempt(db);
  if (first.is_ok()) {
    return finish(std::move(db), first);
  }
  db.reset();
  if (first.code != StatusCode::kCorrupt) {
    // Only damage inside the file is a reason to move it aside. A full disk, an I/O error, a read-only file
    // or missing permissions say nothing about its content: it stays where it is, untouched, for the next
    // start (or a person) to use once the cause is gone.
    if (first.code == StatusCode::kUnsupported || first.code == StatusCode::kBusy ||
        first.code == StatusCode::kInvalid) {
      spdlog::error("store: cannot use {}: {}", params.path, first.message);
    } else {
      spdlog::error(
          "store: cannot use {}: {}; the file is left in place and persistence is disabled "
          "until the next start",
          params.path, first.message);
    }
    return finish(nullptr, first);
  }
  // One error line for the whole move-aside (the operator's one place to look), written once its outcome
  // is known.
  report.problem = first.message;
  std::string moved_to;
  if (Status s = move_aside(params, moved_to); !s.is_ok()) {
    spdlog::error("store: {} is unusable ({}) and cannot be moved aside ({}); persistence is disabled",
                  params.path, first.message, s.message);
    return finish(nullptr, Status::error(s.code, first.message + "; " + s.message));
  }
  report.moved_aside = true;
  report.moved_to = moved_to;
  OpenReport fresh_report;
  Status fresh = attempt(db);
  if (!fresh.is_ok()) {
    spdlog::error(
        "store: {} was unusable ({}) and moved aside to {}; the fresh file failed too ({}); "
        "persistence is disabled",
        params.path, first.message, moved_to, fresh.message);
    return finish(nullptr, fresh);
  }
  // Keep what can be verified: rows of the old file whose checksums still match.
  std::string salvage = "nothing could be read from it";
  const std::string scratch = moved_to + ".salvage";
  if (sqlite3* handle = open_salvage_copy(moved_to, scratch); handle != nullptr) {
    std::unique_ptr<Database> old(new Database(handle));
    std::uint64_t rows = 0;
    if (Status s = db->copy_verified_rows_from(*old, rows); s.is_ok()) {
      report.rows_salvaged = rows;
      salvage = std::to_string(rows) + " verified rows copied into the fresh file";
    } else {
      salvage = "nothing salvaged: " + s.message;
    }
  }
  remove_salvage_copy(scratch);
  spdlog::error("store: {} was unusable ({}); moved it aside to {} and started a fresh file; {}", params.path,
                first.message, moved_to, salvage);
  report.created = true;
  return finish(std::move(db), Status::ok());
}

Status Database::reopen(const DatabaseParams& params, std::unique_ptr<Database>& out) {
  int lock_fd = -1;
  if (out != nullptr) {
    std::swap(lock_fd, out->lock_fd_);
  }
  out.reset();
  if (lock_fd < 0) {
    if (Status s = lock_writer(params.path, lock_fd); !s.is_ok()) {
      return s;
    }
  }
  sqlite3* handle = nullptr;
  Status s = open_handle(params, handle);
  std::unique_ptr<Database> db(handle != nullptr ? new Database(handle) : nullptr);
  if (s.is_ok()) {
    s = db->configure(params);
  }
  if (!s.is_ok()) {
    db.reset();
    ::close(lock_fd);
    return s;
  }
  db->lock_fd_ = lock_fd;
  out = std::move(db);
  return Status::ok();
}

Status Database::open_read_only(const std::string& path, std::unique_ptr<Database>& out) {
  out.reset();
  if (!file_exists(path)) {
    return Status::error(StatusCode::kIoError, "cannot open " + path + ": no such file");
  }
  register_vfs();
  sqlite3* handle = nullptr;
  // Through the VFS the writer uses, so that both share its WAL index (io_vfs.hpp).
  const int rc = sqlite3_open_v2(path.c_str(), &handle, SQLITE_OPEN_READONLY, IoVfs::counting().name());
  std::unique_ptr<Database> db(new Database(handle));
  if (rc != SQLITE_OK) {
    return db->error(("open " + path).c_str(), rc);
  }
  sqlite3_extended_result_codes(handle, 1);
  sqlite3_busy_timeout(handle, DatabaseParams{}.busy_timeout_ms);  // a writer recovering the WAL, briefly
  Statement st(handle, "PRAGMA user_version");
  const int step = st.prepare_rc() == SQLITE_OK ? st.step() : st.prepare_rc();
  if (step != SQLITE_ROW) {
    return db->error(("read schema version of " + path).c_str(), step);
  }
  const std::int64_t version = st.i64(0);
  if (version != kSchemaVersion) {
    return Status::error(version > kSchemaVersion ? StatusCode::kUnsupported : StatusCode::kCorrupt,
                         path + " has schema version " + std::to_string(version) + ", this build reads " +
                             std::to_string(kSchemaVersion));
  }
  out = std::move(db);
  return Status::ok();
}

Status Database::begin_snapshot() {
  if (sqlite3_get_autocommit(db_) == 0) {
    return Status::ok();  // already inside one
  }
  if (Status s = exec("BEGIN", "begin read snapshot"); !s.is_ok()) {
    return s;
  }
  // BEGIN is deferred: the snapshot is taken by the first read.
  Statement st(db_, "SELECT count(*) FROM sqlite_schema");
  const int rc = st.prepare_rc() == SQLITE_OK ? st.step() : st.prepare_rc();
  if (rc != SQLITE_ROW) {
    Status s = error("take read snapshot", rc);
    rollback();
    return s;
  }
  return Status::ok();
}

void Database::end_snapshot() {
  rollback();
}

Status Database::check() {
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
  // Each table as the migrations create it: a flipped bit in the schema text that still parses (a column
  // renamed) would otherwise surface later as "no such column", taken for an I/O problem.
  std::vector<SchemaRow> canonical;
  if (!canonical_schema(canonical)) {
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
  // Row checksums: SQLite verifies structure, not values.
  const auto scan = [&](const char* sql, const char* table, auto&& verify) -> Status {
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

namespace {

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

}  // namespace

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

Status Database::write_period(GameId game, const PsiSample* psi, std::span<const CaseUpdate> cases,
                              std::span<const cbr::CaseId> removed) {
  if (!cases.empty() || !removed.empty()) {
    std::vector<std::byte> blob;
    encode_case_log(cases, removed, blob);
    if (const int rc = append_case_log(db_, blob); rc != SQLITE_DONE) {
      return error("store case changes", rc);
    }
    std::int64_t rows = 0;
    if (const int rc = count_rows(db_, "SELECT count(*) FROM case_log", rows); rc != SQLITE_DONE) {
      return error("count case log rows", rc);
    }
    if (rows >= case_log_fold_rows_) {
      if (Status s = fold_case_log(); !s.is_ok()) {
        return s;
      }
    }
  }
  if (game != 0 && psi != nullptr) {
    if (const int rc = insert_psi(db_, game, *psi); rc != SQLITE_DONE) {
      return error("store PSI sample", rc);
    }
  }
  return Status::ok();
}

Status Database::fold_case_log() {
  CaseState log;
  std::int64_t seq = 0;
  if (const int rc = apply_case_log(db_, log, seq); rc == SQLITE_CORRUPT) {
    return Status::error(StatusCode::kCorrupt, "case_log row " + std::to_string(seq) + " is damaged");
  } else if (rc != SQLITE_DONE) {
    return error("read case log", rc);
  }
  // Deletions first (a case updated after its removal is in `sorted()` again), then the updates in key
  // order, so that they walk the b-tree's pages once each.
  if (const int rc = delete_cases(db_, log.removed_ids()); rc != SQLITE_DONE) {
    return error("fold case log: remove evicted cases", rc);
  }
  if (const int rc = insert_cases(db_, log.sorted()); rc != SQLITE_DONE) {
    return error("fold case log: store case updates", rc);
  }
  if (Status s = exec("DELETE FROM case_log", "fold case log: empty it"); !s.is_ok()) {
    return s;
  }
  return Status::ok();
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
