// A damaged file at start-up (truncated, bit-flipped, not a database) is detected, moved aside with its
// verifiable rows copied into a fresh file, and the fresh store works. Never a crash, never silence.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <sqlite3.h>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <vector>

#include "hal/store/store.hpp"
#include "test/unit/store/store_fixture.hpp"

namespace robogame::store {
namespace {

using testing::GameShape;
using testing::TempDir;

constexpr const char* kMarkerName = "Marker-Name-For-The-Bit-Flip";

StoreParams params_for(const std::string& path) {
  StoreParams p;
  p.database.path = path;
  p.retry_backoff = std::chrono::milliseconds(1);
  return p;
}

// Writes a database with one player and `games` games, closed cleanly (everything checkpointed).
void make_database(const std::string& path, int games) {
  Status status;
  OpenReport report;
  auto store = Store::open(params_for(path), status, report);
  ASSERT_TRUE(status.is_ok()) << status.message;
  store->start();
  PlayerRecord player;
  player.id = 5;
  std::snprintf(player.name, sizeof player.name, "%s", kMarkerName);
  ASSERT_EQ(store->submit_player(player), SubmitResult::kQueued);
  GameShape shape;
  shape.path_samples = 60;
  for (int i = 0; i < games; ++i) {
    testing::play_game(*store, 5, shape);
  }
  ASSERT_TRUE(store->wait_idle(std::chrono::seconds(60)));
}

std::vector<char> read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_all(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Opens the damaged file, expects it moved aside, and plays one game on the fresh store. Returns the report.
OpenReport expect_moved_aside_and_fresh_store_works(const std::string& path) {
  Status status;
  OpenReport report;
  auto store = Store::open(params_for(path), status, report);
  EXPECT_TRUE(status.is_ok()) << status.message;
  EXPECT_TRUE(report.moved_aside);
  EXPECT_FALSE(report.problem.empty());
  EXPECT_TRUE(std::filesystem::exists(report.moved_to)) << report.moved_to;
  EXPECT_NE(report.moved_to.find(".corrupt-"), std::string::npos);
  store->start();
  GameShape shape;
  shape.path_samples = 10;
  testing::play_game(*store, 9, shape);
  EXPECT_TRUE(store->wait_idle(std::chrono::seconds(30)));
  EXPECT_EQ(store->counters().games_durable, 1U);
  EXPECT_EQ(store->counters().events_lost, 0U);
  return report;
}

TEST(Corrupt, TruncatedFileIsMovedAsideAndAFreshStoreWorks) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  make_database(path, 20);
  std::vector<char> bytes = read_all(path);
  ASSERT_GT(bytes.size(), 8192U);
  ASSERT_EQ(::truncate(path.c_str(), static_cast<off_t>(bytes.size() / 2)), 0);
  const OpenReport report = expect_moved_aside_and_fresh_store_works(path);
  EXPECT_EQ(std::filesystem::file_size(report.moved_to), bytes.size() / 2);  // kept as it was found
}

TEST(Corrupt, FlippedBitInAStoredValueIsCaughtByTheRowChecksum) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  make_database(path, 5);
  std::vector<char> bytes = read_all(path);
  const std::string marker(kMarkerName);
  const auto at = std::search(bytes.begin(), bytes.end(), marker.begin(), marker.end());
  ASSERT_NE(at, bytes.end());
  *(at + 3) = static_cast<char>(*(at + 3) ^ 0x04);  // 'k' -> 'o': still valid text, SQLite cannot tell
  write_all(path, bytes);
  const OpenReport report = expect_moved_aside_and_fresh_store_works(path);
  EXPECT_NE(report.problem.find("checksum"), std::string::npos) << report.problem;
  // Everything else verified and was kept: only the damaged player row is gone.
  EXPECT_GT(report.rows_salvaged, 5U);
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::open_read_only(path, db).is_ok());
  std::vector<PlayerRecord> players;
  ASSERT_TRUE(db->players(players).is_ok());
  EXPECT_TRUE(players.empty());
  std::size_t games = 0;
  ASSERT_TRUE(db->for_each_game(5, [&](const StoredGame&) { ++games; }).is_ok());
  EXPECT_EQ(games, 5U);
}

TEST(Corrupt, FlippedBitInTheHeaderOrABtreePageIsDetected) {
  for (const std::size_t offset : {std::size_t{0}, std::size_t{512}, std::size_t{1024 + 3}}) {
    SCOPED_TRACE("bit flipped at byte " + std::to_string(offset));
    TempDir dir;
    const std::string path = dir.file("game.db");
    make_database(path, 5);
    std::vector<char> bytes = read_all(path);
    ASSERT_GT(bytes.size(), offset);
    bytes[offset] = static_cast<char>(bytes[offset] ^ 0x10);
    write_all(path, bytes);
    expect_moved_aside_and_fresh_store_works(path);
  }
}

// Opens `path` (damaged) with Database::open and expects it moved aside exactly as `original`.
void expect_moved_aside_byte_for_byte(const std::string& path, const std::vector<char>& original) {
  DatabaseParams params;
  params.path = path;
  std::unique_ptr<Database> db;
  OpenReport report;
  const Status status = Database::open(params, db, report);
  ASSERT_TRUE(status.is_ok()) << status.message;
  ASSERT_TRUE(report.moved_aside);
  EXPECT_TRUE(read_all(report.moved_to) == original) << "the moved-aside file differs from the damaged one";
  EXPECT_FALSE(std::filesystem::exists(report.moved_to + "-journal"));
}

// A file in rollback-journal mode (written by SQLite's own shell, or restored from an old copy) is checked
// before open() switches it to WAL: the switch rewrites header bytes, and the moved-aside copy must be the
// damaged file as it was. An older schema is not migrated before the check either.
TEST(Corrupt, ADamagedRollbackJournalFileIsMovedAsideByteForByte) {
  for (const bool older_schema : {false, true}) {
    SCOPED_TRACE(older_schema ? "schema version 1" : "this build's schema");
    TempDir dir;
    const std::string path = dir.file("game.db");
    make_database(path, 3);
    {
      sqlite3* raw = nullptr;
      ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
      const char* sql = older_schema
                            ? "DROP TABLE case_log; PRAGMA user_version=1; PRAGMA journal_mode=DELETE"
                            : "PRAGMA journal_mode=DELETE";
      EXPECT_EQ(sqlite3_exec(raw, sql, nullptr, nullptr, nullptr), SQLITE_OK);
      sqlite3_close(raw);
    }
    std::vector<char> bytes = read_all(path);
    ASSERT_GT(bytes.size(), 19U);
    ASSERT_EQ(bytes[18], 1);  // rollback journal
    const std::string marker(kMarkerName);
    const auto at = std::search(bytes.begin(), bytes.end(), marker.begin(), marker.end());
    ASSERT_NE(at, bytes.end());
    *(at + 3) = static_cast<char>(*(at + 3) ^ 0x04);  // caught by the row checksum only
    write_all(path, bytes);
    expect_moved_aside_byte_for_byte(path, bytes);
  }
}

// A damaged file with committed transactions still in its WAL: the failed check closes its connection
// without a checkpoint, so the file and its -wal are moved aside as they were (a checkpoint would have
// written the WAL's pages into the file and removed the WAL).
TEST(Corrupt, ADamagedFileIsMovedAsideWithItsWalAsTheyWere) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  make_database(path, 3);
  std::vector<char> bytes = read_all(path);
  const std::string marker(kMarkerName);
  const auto at = std::search(bytes.begin(), bytes.end(), marker.begin(), marker.end());
  ASSERT_NE(at, bytes.end());
  *(at + 3) = static_cast<char>(*(at + 3) ^ 0x04);  // caught by the row checksum only
  write_all(path, bytes);
  {
    // Another page changed in the WAL, left there: no checkpoint when this connection closes.
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
    sqlite3_db_config(raw, SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 1, nullptr);
    EXPECT_EQ(sqlite3_exec(raw, "PRAGMA journal_mode=WAL; UPDATE games SET duration_ns = duration_ns + 1",
                           nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(raw);
  }
  const std::vector<char> file = read_all(path);
  const std::vector<char> wal = read_all(path + "-wal");
  ASSERT_FALSE(wal.empty());
  DatabaseParams params;
  params.path = path;
  std::unique_ptr<Database> db;
  OpenReport report;
  ASSERT_TRUE(Database::open(params, db, report).is_ok());
  ASSERT_TRUE(report.moved_aside);
  EXPECT_TRUE(read_all(report.moved_to) == file) << "the moved-aside file differs from the damaged one";
  EXPECT_TRUE(read_all(report.moved_to + "-wal") == wal) << "the moved-aside WAL differs";
}

// The store fuzzer's finding (test/fuzz/store/corpus/regression_damaged_rollback_journal_file.db): a
// damaged rollback-journal file whose moved-aside copy had its journal-mode header bytes rewritten.
TEST(Corrupt, TheFuzzersDamagedRollbackJournalFileIsMovedAsideByteForByte) {
  const std::vector<char> input =
      read_all(std::string(ROBOGAME_SOURCE_DIR) +
               "/test/fuzz/store/corpus/regression_damaged_rollback_journal_file.db");
  ASSERT_EQ(input.size(), 5120U);
  TempDir dir;
  const std::string path = dir.file("game.db");
  write_all(path, input);
  expect_moved_aside_byte_for_byte(path, input);
}

TEST(Corrupt, AFileThatIsNoDatabaseIsMovedAside) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  std::vector<char> garbage(3000);
  std::mt19937 rng(7);
  for (char& c : garbage) {
    c = static_cast<char>(rng() & 0xFF);
  }
  write_all(path, garbage);
  const OpenReport report = expect_moved_aside_and_fresh_store_works(path);
  EXPECT_NE(report.problem.find("not a database"), std::string::npos) << report.problem;
}

// What a file holds, table by table, as read through the store's own readers.
struct Contents {
  std::size_t players = 0;
  std::size_t cases = 0;
  std::set<GameId> games;
  std::size_t psi_samples = 0;
  std::size_t paths = 0;
};
Contents contents_of(const std::string& path) {
  Contents c;
  std::unique_ptr<Database> db;
  const Status open = Database::open_read_only(path, db);
  EXPECT_TRUE(open.is_ok()) << open.message;
  if (!open.is_ok()) {
    return c;
  }
  std::vector<PlayerRecord> players;
  EXPECT_TRUE(db->players(players).is_ok());
  c.players = players.size();
  // The cases of the player make_database plays (not those of the game played on the fresh store).
  EXPECT_TRUE(
      db->for_each_case([&](const CaseUpdate& u) { c.cases += u.value.player == 5 ? 1 : 0; }).is_ok());
  EXPECT_TRUE(db->for_each_game(0, [&](const StoredGame& g) { c.games.insert(g.id); }).is_ok());
  for (const GameId id : c.games) {
    std::vector<PsiSample> psi;
    std::vector<PathSample> samples;
    EXPECT_TRUE(db->psi_history(id, psi).is_ok());
    EXPECT_TRUE(db->path(id, samples).is_ok());
    c.psi_samples += psi.size();
    c.paths += samples.empty() ? 0 : 1;
  }
  return c;
}

// Issue 19, case 5: one flipped bit in a table's CREATE statement made the schema unparsable, and the
// salvage copied "0 verified rows" although every b-tree under it was intact. Now the salvage puts the
// schema text back in a scratch copy and reads every table.
TEST(Corrupt, AFlippedBitInTheSchemaTextCostsNoRow) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  make_database(path, 6);
  const Contents before = contents_of(path);
  ASSERT_EQ(before.games.size(), 6U);
  std::vector<char> bytes = read_all(path);
  const std::string create = "CREATE TABLE games(";
  const auto at = std::search(bytes.begin(), bytes.end(), create.begin(), create.end());
  ASSERT_NE(at, bytes.end());
  *(at + static_cast<std::ptrdiff_t>(create.size()) - 1) ^= 0x01;  // '(' -> ')'
  write_all(path, bytes);

  const OpenReport report = expect_moved_aside_and_fresh_store_works(path);
  EXPECT_NE(report.problem.find("malformed database schema"), std::string::npos) << report.problem;
  const Contents after = contents_of(path);
  EXPECT_EQ(after.players, before.players);
  EXPECT_EQ(after.cases, before.cases);
  EXPECT_EQ(after.games.size(), before.games.size() + 1);  // + the game played on the fresh store
  EXPECT_TRUE(
      std::includes(after.games.begin(), after.games.end(), before.games.begin(), before.games.end()));
  EXPECT_GE(after.psi_samples, before.psi_samples);
  EXPECT_EQ(after.paths, before.paths + 1);
  EXPECT_GT(report.rows_salvaged, before.players + before.games.size() + before.psi_samples + before.paths);
}

// Salvage reads row by row: a damaged leaf page in the middle of a table costs the rows on that page, not
// the rows after it.
TEST(Corrupt, ADamagedPageInTheMiddleOfATableCostsOnlyItsRows) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  make_database(path, 120);
  const Contents before = contents_of(path);
  ASSERT_EQ(before.games.size(), 120U);
  // The leaf pages of the games table, from SQLite's own page statistics.
  std::vector<std::pair<std::int64_t, std::int64_t>> leaves;  // page number, rows on it
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
    sqlite3_stmt* st = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db,
                                 "SELECT pageno, ncell FROM dbstat WHERE name = 'games' AND pagetype = 'leaf'"
                                 " ORDER BY path",
                                 -1, &st, nullptr),
              SQLITE_OK)
        << sqlite3_errmsg(db);
    while (sqlite3_step(st) == SQLITE_ROW) {
      leaves.emplace_back(sqlite3_column_int64(st, 0), sqlite3_column_int64(st, 1));
    }
    sqlite3_finalize(st);
    sqlite3_close_v2(db);
  }
  ASSERT_GE(leaves.size(), 5U);
  const auto [page, rows_on_page] = leaves[leaves.size() / 2];
  std::vector<char> bytes = read_all(path);
  const std::size_t page_start = static_cast<std::size_t>(page - 1) * 512;
  ASSERT_LT(page_start + 512, bytes.size());
  bytes[page_start] = static_cast<char>(0x6B);  // no valid b-tree page type
  write_all(path, bytes);

  const OpenReport report = expect_moved_aside_and_fresh_store_works(path);
  const Contents after = contents_of(path);
  // Every game but those on the damaged page, + the one played on the fresh store.
  EXPECT_EQ(after.games.size(), before.games.size() - static_cast<std::size_t>(rows_on_page) + 1)
      << report.problem;
  EXPECT_TRUE(after.games.count(*before.games.rbegin()) == 1);  // a game after the damage
  EXPECT_EQ(after.cases, before.cases);
  EXPECT_EQ(after.players, before.players);
}

// Random single-bit flips anywhere: the store either finds the file sound (the flip hit unused space) or
// moves it aside; in both cases it opens and works.
TEST(Corrupt, RandomBitFlipsNeverCrashAndNeverLeaveTheStoreUnusable) {
  TempDir dir;
  const std::string original = dir.file("original.db");
  make_database(original, 8);
  const std::vector<char> clean = read_all(original);
  std::mt19937 rng(2024);
  int moved = 0;
  for (int i = 0; i < 40; ++i) {
    std::vector<char> bytes = clean;
    const std::size_t at = rng() % bytes.size();
    bytes[at] = static_cast<char>(bytes[at] ^ (1 << (rng() % 8)));
    const std::string path = dir.file("flip" + std::to_string(i) + ".db");
    write_all(path, bytes);
    Status status;
    OpenReport report;
    auto store = Store::open(params_for(path), status, report);
    ASSERT_TRUE(status.is_ok()) << "flip at " << at << ": " << status.message;
    moved += report.moved_aside ? 1 : 0;
    store->start();
    GameShape shape;
    shape.path_samples = 10;
    shape.evaluation_periods = 1;
    testing::play_game(*store, 5, shape);
    ASSERT_TRUE(store->wait_idle(std::chrono::seconds(30)));
    EXPECT_EQ(store->counters().games_durable, 1U) << "flip at " << at;
  }
  EXPECT_GT(moved, 0);
}

}  // namespace
}  // namespace robogame::store
