#include "hal/store/store.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>

#include "hal/store/crc32c.hpp"
#include "hal/store/io_vfs.hpp"
#include "hal/store/path_codec.hpp"
#include "test/support/alloc_counter.hpp"
#include "test/unit/store/store_fixture.hpp"
#include "test/unit/store/verify.hpp"

namespace robogame::store {
namespace {

using testing::GameShape;
using testing::TempDir;

StoreParams params_for(const std::string& path) {
  StoreParams p;
  p.database.path = path;
  p.retry_backoff = std::chrono::milliseconds(1);
  return p;
}

std::unique_ptr<Store> open_store(const StoreParams& p) {
  Status status;
  OpenReport report;
  auto store = Store::open(p, status, report);
  EXPECT_TRUE(status.is_ok()) << status.message;
  return store;
}

// A started store on `path` that has committed one reference game of player 1.
std::unique_ptr<Store> store_with_one_game(const std::string& path) {
  auto store = open_store(params_for(path));
  store->start();
  testing::play_game(*store, 1, GameShape{});
  EXPECT_TRUE(store->wait_idle(std::chrono::seconds(30)));
  return store;
}

// Bytes this process has caused to be written to storage (Linux task I/O accounting), or -1.
long long proc_write_bytes() {
  std::ifstream io("/proc/self/io");
  std::string key;
  long long value = 0;
  while (io >> key >> value) {
    if (key == "write_bytes:") {
      return value;
    }
  }
  return -1;
}

TEST(Crc32c, MatchesTheStandardCheckValue) {
  const char* text = "123456789";
  EXPECT_EQ(crc32c(std::as_bytes(std::span(text, 9))), 0xE3069283U);
}

// The iSCSI test vectors (RFC 3720, B.4): 32 bytes each, so the eight-byte steps are taken too.
TEST(Crc32c, MatchesTheIscsiTestVectorsAndExtendsInPieces) {
  std::array<std::uint8_t, 32> zeros{};
  std::array<std::uint8_t, 32> ones{};
  std::array<std::uint8_t, 32> rising{};
  for (std::size_t i = 0; i < 32; ++i) {
    ones[i] = 0xFF;
    rising[i] = static_cast<std::uint8_t>(i);
  }
  EXPECT_EQ(crc32c(std::as_bytes(std::span(zeros))), 0x8A9136AAU);
  EXPECT_EQ(crc32c(std::as_bytes(std::span(ones))), 0x62A8AB43U);
  EXPECT_EQ(crc32c(std::as_bytes(std::span(rising))), 0x46DD794EU);
  // Any split gives the same checksum as one pass.
  const auto all = std::as_bytes(std::span(rising));
  for (std::size_t cut = 0; cut <= all.size(); ++cut) {
    EXPECT_EQ(crc32c(all.subspan(cut), crc32c(all.first(cut))), 0x46DD794EU) << cut;
  }
}

TEST(PathCodec, RoundTripsToFixedPointAndKeepsMissingPerson) {
  std::vector<PathSample> samples;
  for (std::uint32_t i = 0; i < 100; ++i) {
    samples.push_back(testing::make_sample(i, 500));
  }
  std::vector<std::byte> blob;
  encode_path(samples, blob);
  EXPECT_EQ(blob.size(), kPathHeaderBytes + 100 * kPathSampleBytes);
  std::vector<PathSample> back;
  ASSERT_TRUE(decode_path(blob, back));
  ASSERT_EQ(back.size(), samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    EXPECT_EQ(back[i].t_ms, samples[i].t_ms);
    EXPECT_EQ(std::isnan(back[i].person_x), std::isnan(samples[i].person_x)) << i;
    if (!std::isnan(samples[i].person_x)) {
      EXPECT_NEAR(back[i].person_x, samples[i].person_x, 0.006F);
      EXPECT_NEAR(back[i].person_y, samples[i].person_y, 0.006F);
    }
    EXPECT_NEAR(back[i].robot_x, samples[i].robot_x, 0.006F);
    EXPECT_NEAR(back[i].robot_heading, samples[i].robot_heading, 0.0001F);
  }
  blob.pop_back();
  EXPECT_FALSE(decode_path(blob, back));
  EXPECT_TRUE(back.empty());
}

TEST(PathCodec, DistanceSkipsStepsWithoutAPerson) {
  std::vector<PathSample> samples(4);
  samples[0].person_x = 0.0F;
  samples[0].person_y = 0.0F;
  samples[1].person_x = 3.0F;
  samples[1].person_y = 4.0F;
  // samples[2] has no person
  samples[3].person_x = 100.0F;
  samples[3].person_y = 0.0F;
  EXPECT_DOUBLE_EQ(person_distance_m(samples), 5.0);
}

TEST(Store, StoresEveryRecordKindAndReadsItBack) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  std::vector<GameId> acked;
  StoreParams p = params_for(path);
  p.on_game_durable = [&acked](GameId id) { acked.push_back(id); };
  GameId first = 0;
  {
    auto store = open_store(p);
    store->start();
    PlayerRecord player;
    player.id = 7;
    std::snprintf(player.name, sizeof player.name, "Ingrid");
    player.created_wall_ns = 42;
    EXPECT_EQ(store->submit_player(player), SubmitResult::kQueued);
    first = testing::play_game(*store, 7, GameShape{});
    testing::play_game(*store, 7, GameShape{});
    ASSERT_TRUE(store->wait_idle(std::chrono::seconds(30)));
    const StoreCounters c = store->counters();
    EXPECT_EQ(c.games_durable, 2U);
    EXPECT_EQ(c.last_durable_game, first + 1);
    EXPECT_EQ(c.queue_full, 0U);
    EXPECT_EQ(c.events_lost, 0U);
    // 2 games x (3 periods, the first with the start, + the last period with the end) + the player.
    EXPECT_EQ(c.transactions, 9U);
  }
  EXPECT_EQ(acked, (std::vector<GameId>{first, first + 1}));

  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::open_read_only(path, db).is_ok());
  EXPECT_TRUE(db->check().is_ok());
  std::vector<PlayerRecord> players;
  ASSERT_TRUE(db->players(players).is_ok());
  ASSERT_EQ(players.size(), 1U);
  EXPECT_STREQ(players[0].name, "Ingrid");
  std::vector<StoredGame> games;
  ASSERT_TRUE(db->for_each_game(7, [&](const StoredGame& g) { games.push_back(g); }).is_ok());
  ASSERT_EQ(games.size(), 2U);
  EXPECT_EQ(games[0].id, first);
  EXPECT_NE(games[0].result, GameResult::kRunning);
  EXPECT_EQ(games[0].evaluation_periods, 4U);
  EXPECT_FLOAT_EQ(games[0].psi_end, 0.7F);
  std::vector<PsiSample> psi;
  ASSERT_TRUE(db->psi_history(first, psi).is_ok());
  ASSERT_EQ(psi.size(), 4U);
  EXPECT_EQ(psi[3].period, 3U);
  EXPECT_FLOAT_EQ(psi[3].psi, 0.65F);
  std::vector<PathSample> samples;
  ASSERT_TRUE(db->path(first, samples).is_ok());
  EXPECT_EQ(samples.size(), 600U);
  EXPECT_EQ(samples[599].t_ms, 599 * 500);
  // The case base loads into a fixed arena; a small arena reports that it was too small.
  std::array<cbr::Case, 8> small{};
  std::size_t count = 0;
  std::size_t total = 0;
  ASSERT_TRUE(db->load_cases(7, small, count, total).is_ok());
  EXPECT_EQ(count, 8U);
  EXPECT_GT(total, 8U);
  EXPECT_LE(total, 96U);  // 2 games x 4 periods x 12 updates, some of the same case
}

TEST(Store, LoadsTheCaseBaseBeforeStartAndContinuesGameIds) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  GameId last = 0;
  {
    auto store = open_store(params_for(path));
    store->start();
    last = testing::play_game(*store, 3, GameShape{});
  }
  auto store = open_store(params_for(path));
  std::array<cbr::Case, 64> arena{};
  std::size_t count = 0;
  std::size_t total = 0;
  ASSERT_TRUE(store->load_cases(3, arena, count, total).is_ok());
  EXPECT_EQ(count, total);
  EXPECT_GT(count, 0U);
  EXPECT_EQ(arena[0].player, 3U);
  EXPECT_EQ(store->reserve_game_id(), last + 1);
  store->start();
  EXPECT_EQ(store->load_cases(3, arena, count, total).code, StatusCode::kInvalid);
}

TEST(Store, AGameInterruptedBeforeItsEndIsMarkedAbandonedAtNextStart) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  GameId id = 0;
  {
    auto store = open_store(params_for(path));
    store->start();
    id = store->reserve_game_id();
    StoredGame g;
    g.id = id;
    g.player = 1;
    ASSERT_EQ(store->submit_game_start(g), SubmitResult::kQueued);
    ASSERT_EQ(store->submit_evaluation(id, PsiSample{}, std::span<const CaseUpdate>()),
              SubmitResult::kQueued);
    ASSERT_TRUE(store->wait_idle(std::chrono::seconds(10)));
  }
  Status status;
  OpenReport report;
  auto store = Store::open(params_for(path), status, report);
  ASSERT_TRUE(status.is_ok());
  EXPECT_EQ(report.games_marked_abandoned, 1U);
  store.reset();
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::open_read_only(path, db).is_ok());
  std::vector<StoredGame> games;
  ASSERT_TRUE(db->for_each_game(0, [&](const StoredGame& g) { games.push_back(g); }).is_ok());
  ASSERT_EQ(games.size(), 1U);
  EXPECT_EQ(games[0].id, id);
  EXPECT_EQ(games[0].result, GameResult::kAbandoned);
}

TEST(Store, SchemaVersionIsSetAndANewerFileIsLeftUntouched) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  { open_store(params_for(path)); }
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(raw, "PRAGMA user_version", -1, &st, nullptr);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(st, 0), kSchemaVersion);
  sqlite3_finalize(st);
  sqlite3_prepare_v2(raw, "PRAGMA journal_mode", -1, &st, nullptr);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "wal");
  sqlite3_finalize(st);
  ASSERT_EQ(sqlite3_exec(raw, "PRAGMA user_version=99", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(raw);

  Status status;
  OpenReport report;
  auto store = Store::open(params_for(path), status, report);
  EXPECT_EQ(status.code, StatusCode::kUnsupported);
  EXPECT_NE(status.message.find("99"), std::string::npos) << status.message;
  EXPECT_FALSE(report.moved_aside);
  EXPECT_TRUE(store->counters().disabled);
  EXPECT_EQ(store->submit_game_end(StoredGame{1, 1, 0, 0, 0, GameResult::kPositive, 1, 0.5F, 0.5F}),
            SubmitResult::kDisabled);
  EXPECT_EQ(store->counters().disabled_drops, 1U);
  EXPECT_TRUE(std::filesystem::exists(path));
}

// A file of schema version 1 (no case log: every case change went into the cases table) is migrated at
// start-up and keeps its cases; new changes then go through the case log.
TEST(Store, AVersion1FileIsMigratedAndKeepsItsCases) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  StoreParams p = params_for(path);
  p.database.case_log_fold_rows = 1;  // every change straight into the cases table, as version 1 had them
  std::vector<CaseUpdate> before;
  {
    auto store = open_store(p);
    store->start();
    testing::play_game(*store, 4, GameShape{});
    ASSERT_TRUE(store->wait_idle(std::chrono::seconds(30)));
  }
  {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(raw, "DROP TABLE case_log; PRAGMA user_version=1", nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(raw);
  }
  Status status;
  OpenReport report;
  auto store = Store::open(params_for(path), status, report);
  ASSERT_TRUE(status.is_ok()) << status.message;
  EXPECT_EQ(report.schema_version_found, 1);
  EXPECT_FALSE(report.moved_aside);
  std::array<cbr::Case, 64> arena{};
  std::size_t count = 0;
  std::size_t total = 0;
  ASSERT_TRUE(store->load_cases(4, arena, count, total).is_ok());
  EXPECT_GT(count, 10U);
  store->start();
  testing::play_game(*store, 4, GameShape{});
  ASSERT_TRUE(store->wait_idle(std::chrono::seconds(30)));
  EXPECT_EQ(store->counters().games_durable, 1U);
  store.reset();
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::open_read_only(path, db).is_ok());
  EXPECT_TRUE(db->check().is_ok());
  std::size_t games = 0;
  ASSERT_TRUE(db->for_each_game(4, [&](const StoredGame&) { ++games; }).is_ok());
  EXPECT_EQ(games, 2U);
}

TEST(Store, ProducerNeitherAllocatesNorBlocksAndAFullQueueIsCounted) {
  TempDir dir;
  auto store = open_store(params_for(dir.file("game.db")));
  // Not started: nothing drains the queue, so it fills up.
  std::array<CaseUpdate, 40> updates{};
  std::array<PathSample, 100> samples{};
  StoredGame game{1, 1, 0, 0, 0, GameResult::kPositive, 1, 0.5F, 0.5F};
  std::size_t queued = 0;
  std::size_t refused = 0;
  {
    robogame::test::AllocationScope scope;
    for (int i = 0; i < 200; ++i) {
      const SubmitResult a = store->submit_evaluation(1, PsiSample{}, updates);  // 3 + 1 messages
      const SubmitResult b = store->submit_path(1, samples);                     // 4 messages
      const SubmitResult c = store->submit_game_end(game);                       // 1 message
      for (SubmitResult r : {a, b, c}) {
        (r == SubmitResult::kQueued ? queued : refused) += 1;
        EXPECT_NE(r, SubmitResult::kInvalid);
      }
    }
    EXPECT_EQ(scope.allocations(), 0U);
  }
  EXPECT_GT(refused, 0U);
  const StoreCounters c = store->counters();
  EXPECT_EQ(c.queue_full, refused);
  EXPECT_EQ(c.events_queued, queued);
  std::array<CaseUpdate, Store::kQueueCapacity * Store::kCasesPerMessage> too_many{};
  EXPECT_EQ(store->submit_evaluation(1, PsiSample{}, too_many), SubmitResult::kInvalid);
}

// A live file is read through a copy that the writer thread writes between two transactions: the copy holds
// every game acknowledged before it was asked for, is a sound file of its own, and the writer goes on.
TEST(Store, ACopyOfTheLiveFileHoldsEveryAcknowledgedGameWhileTheWriterGoesOn) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  std::atomic<std::uint64_t> acked{0};
  StoreParams p = params_for(path);
  p.on_game_durable = [&acked](GameId) { acked.fetch_add(1); };
  auto store = open_store(p);
  store->start();
  GameShape shape;
  shape.path_samples = 60;
  for (int i = 0; i < 3; ++i) {
    testing::play_game(*store, 2, shape);
  }
  ASSERT_TRUE(store->wait_idle(std::chrono::seconds(30)));
  const auto games_in = [](const std::string& file) {
    std::unique_ptr<Database> reader;
    const Status s = Database::open_read_only(file, reader);
    EXPECT_TRUE(s.is_ok()) << s.message;
    std::size_t n = 0;
    if (s.is_ok()) {
      EXPECT_TRUE(reader->check().is_ok());
      EXPECT_TRUE(reader->for_each_game(0, [&](const StoredGame&) { ++n; }).is_ok());
    }
    return n;
  };
  const std::string first = dir.file("copy-1.db");
  ASSERT_TRUE(store->write_copy(first, std::chrono::seconds(10)).is_ok());
  EXPECT_FALSE(std::filesystem::exists(first + ".partial"));
  EXPECT_EQ(games_in(first), 3U);
  // Games submitted right before the request are in the copy: it is served after the queue is drained.
  for (int i = 0; i < 3; ++i) {
    testing::play_game(*store, 2, shape);
  }
  const std::string second = dir.file("copy-2.db");
  ASSERT_TRUE(store->write_copy(second, std::chrono::seconds(10)).is_ok());
  EXPECT_EQ(acked.load(), 6U);
  EXPECT_EQ(games_in(second), 6U);
  // An existing file is never overwritten.
  const Status again = store->write_copy(second, std::chrono::seconds(10));
  EXPECT_EQ(again.code, StatusCode::kInvalid) << again.message;
  EXPECT_EQ(games_in(second), 6U);
  testing::play_game(*store, 2, shape);
  ASSERT_TRUE(store->wait_idle(std::chrono::seconds(30)));
  EXPECT_EQ(acked.load(), 7U);
}

// One writer per file: a second one (a second service, a simulator) is refused with kBusy and the file is
// neither touched nor moved aside.
TEST(Store, ASecondWriterIsRefusedWhileTheFirstHasTheFile) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  auto store = store_with_one_game(path);
  DatabaseParams second;
  second.path = path;
  std::unique_ptr<Database> db;
  OpenReport report;
  const Status s = Database::open(second, db, report);
  EXPECT_EQ(s.code, StatusCode::kBusy) << s.message;
  EXPECT_NE(s.message.find("open for writing in another process"), std::string::npos) << s.message;
  EXPECT_EQ(db, nullptr);
  EXPECT_FALSE(report.moved_aside);
  store.reset();  // the first writer stops: the file is free again
  EXPECT_TRUE(Database::open(second, db, report).is_ok());
}

// The WAL index is in the writer's heap: nothing beside the database (no PATH-shm) and nothing on tmpfs.
TEST(Store, TheWalIndexIsInTheWritersMemoryAndNoFileHoldsIt) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  const auto index_files = [] {
    std::size_t n = 0;
    for (const auto& entry : std::filesystem::directory_iterator("/dev/shm")) {
      n += entry.path().filename().string().rfind("game.db-", 0) == 0 ? 1 : 0;
    }
    return n;
  };
  const std::size_t before = index_files();
  auto store = store_with_one_game(path);
  EXPECT_TRUE(std::filesystem::exists(path + "-wal"));
  EXPECT_FALSE(std::filesystem::exists(path + "-shm"));
  EXPECT_EQ(index_files(), before);
}

// A program that opens the live file with SQLite's own VFS (the sqlite3 shell) can neither write nor read
// it: the writer holds the file's lock for as long as it is open. It is told busy at once.
TEST(Store, AProgramWithSqlitesOwnVfsCannotWriteTheLiveFile) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  auto store = store_with_one_game(path);
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READWRITE, nullptr), SQLITE_OK);
  const int write_rc = sqlite3_exec(raw, "DELETE FROM games", nullptr, nullptr, nullptr) & 0xFF;
  EXPECT_EQ(write_rc, SQLITE_BUSY) << sqlite3_errmsg(raw);
  // Nor read it (so it never opens the WAL, and a checkpoint it asks for has nothing to act on).
  const int read_rc = sqlite3_exec(raw, "SELECT count(*) FROM games", nullptr, nullptr, nullptr) & 0xFF;
  EXPECT_EQ(read_rc, SQLITE_BUSY) << sqlite3_errmsg(raw);
  sqlite3_close(raw);
  // The writer goes on, and the file holds everything.
  const GameId id = testing::play_game(*store, 1, GameShape{});
  ASSERT_TRUE(store->wait_idle(std::chrono::seconds(30)));
  EXPECT_EQ(store->counters().games_durable, 2U);
  store.reset();
  EXPECT_EQ(testing::expect_acknowledged_present(path, {id - 1, id}), 2U);
}

// A reader of a file that a writer has open is refused at once with kBusy naming the lock (it never waits
// and never sees "database is locked"); once the writer has closed, it reads the file, and while it reads,
// a writer cannot start on the file.
TEST(Store, AReaderOfALiveFileIsRefusedAtOnceAndReadsItOnceTheWriterHasClosed) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  auto store = store_with_one_game(path);
  std::unique_ptr<Database> reader;
  const auto begun = std::chrono::steady_clock::now();
  Status s = Database::open_read_only(path, reader);
  EXPECT_LT(std::chrono::steady_clock::now() - begun, std::chrono::seconds(1));  // a hang guard
  EXPECT_EQ(s.code, StatusCode::kBusy) << s.message;
  EXPECT_NE(s.message.find("in use by a running service"), std::string::npos) << s.message;
  EXPECT_EQ(reader, nullptr);
  store.reset();
  s = Database::open_read_only(path, reader);
  ASSERT_TRUE(s.is_ok()) << s.message;
  ASSERT_TRUE(reader->begin_snapshot().is_ok());
  EXPECT_TRUE(reader->check().is_ok());
  DatabaseParams writer;
  writer.path = path;
  std::unique_ptr<Database> db;
  OpenReport report;
  EXPECT_EQ(Database::open(writer, db, report).code, StatusCode::kBusy);
  reader.reset();
  EXPECT_TRUE(Database::open(writer, db, report).is_ok());
}

// Measures what one reference game costs the flash, in production timing: every event is committed before
// the next one comes (evaluation periods are 20 s or more apart). Printed: every byte SQLite hands to the
// file system through the counting VFS (database and WAL, checkpoints included), the 4 KiB blocks those
// writes found clean (what the kernel charges for them), and the kernel's own write_bytes of the process.
// The WAL index is on tmpfs, which the kernel never writes back, so the last two agree. Asserted: the first
// two within the aim of 64 KiB.
TEST(Store, BytesWrittenPerReferenceGameStayUnder64KiB) {
  TempDir dir;
  StoreParams sp = params_for(dir.file("game.db"));
  auto store = open_store(sp);
  store->start();
  const auto after_event = [&] { ASSERT_TRUE(store->wait_idle(std::chrono::seconds(30))); };
  const GameShape shape;
  for (int i = 0; i < 20; ++i) {  // warm up: the case base grows to its steady size
    testing::play_game(*store, 1, shape, 1, after_event);
  }
  const IoCounters vfs_before = IoVfs::counting().counters();
  const long long kernel_before = proc_write_bytes();
  const std::uint64_t transactions_before = store->counters().transactions;
  constexpr int kGames =
      240;  // several checkpoints (every 4000 WAL pages, about 90 games) and case log folds
  for (int i = 0; i < kGames; ++i) {
    testing::play_game(*store, 1, shape, 1, after_event);
  }
  const IoCounters vfs = IoVfs::counting().counters();
  const long long kernel_after = proc_write_bytes();
  const auto per_game = [](std::uint64_t n) { return static_cast<double>(n) / kGames; };
  const double vfs_per_game = per_game(vfs.bytes_written - vfs_before.bytes_written);
  std::printf(
      "bytes per reference game (5 min, 600 path samples, 4 periods x 12 case updates), page size %d, "
      "checkpoint every %d pages, case log folded at %d rows:\n",
      sp.database.page_size, sp.database.wal_autocheckpoint_pages, sp.database.case_log_fold_rows);
  std::printf("  through SQLite's VFS (db + WAL + checkpoints): %.0f (WAL %.0f, database %.0f)\n",
              vfs_per_game, per_game(vfs.wal_bytes_written - vfs_before.wal_bytes_written),
              per_game(vfs.db_bytes_written - vfs_before.db_bytes_written));
  std::printf("  4 KiB blocks those writes found clean:        %.0f\n",
              per_game((vfs.blocks_dirtied - vfs_before.blocks_dirtied) * kKernelPageBytes));
  if (kernel_before >= 0 && kernel_after >= 0) {
    std::printf("  kernel write_bytes of the process:            %.0f\n",
                static_cast<double>(kernel_after - kernel_before) / kGames);
  }
  std::printf("  transactions per game: %.1f\n",
              per_game(store->counters().transactions - transactions_before));
  EXPECT_EQ(store->counters().events_lost, 0U);
  EXPECT_LE(vfs_per_game, 64.0 * 1024.0);
  // What the kernel charges (the counted model; the kernel's own figure above agrees on a disk file system).
  EXPECT_LE(per_game((vfs.blocks_dirtied - vfs_before.blocks_dirtied) * kKernelPageBytes), 64.0 * 1024.0);
}

}  // namespace
}  // namespace robogame::store
