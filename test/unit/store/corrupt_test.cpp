// A damaged file at start-up (truncated, bit-flipped, not a database) is detected, moved aside with its
// verifiable rows copied into a fresh file, and the fresh store works. Never a crash, never silence.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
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
