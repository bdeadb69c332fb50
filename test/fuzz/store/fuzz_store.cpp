// Fuzzes the store's start-up (hal/store Database::open with its checks, migrations and salvage): the input
// is written as the database file in a fresh folder under /dev/shm (a RAM file system, so that many runs fit
// in the time) and opened as the service opens it. Checked:
//  - a file that opens is consistent: FUZZ_CHECK() passes, the cases and games can be read, every case loaded
//    holds finite numbers and a PSI in [0, 1], and opening it again finds nothing to repair;
//  - a file that is refused (newer schema, invalid) is left exactly as it was;
//  - a file that is moved aside is kept under the name reported, byte for byte, and a fresh store opens in
//    its place;
//  - open never leaves a Database behind when it fails.

#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "hal/store/database.hpp"
#include "test/fuzz/fuzz_check.hpp"

namespace store = robogame::store;

namespace {

std::vector<std::uint8_t> slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void check_consistent(store::Database& db) {
  FUZZ_CHECK(db.check().is_ok());
  static std::array<robogame::cbr::Case, 4096> arena;
  std::size_t count = 0;
  std::size_t total = 0;
  FUZZ_CHECK(db.load_cases(0, arena, count, total).is_ok());
  FUZZ_CHECK(count <= arena.size() && count <= total);
  for (std::size_t i = 0; i < count; ++i) {
    const robogame::cbr::Case& c = arena[i];
    FUZZ_CHECK(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.heading));
    FUZZ_CHECK(c.psi >= 0.0F && c.psi <= 1.0F);
  }
  store::GameId max_id = 0;
  FUZZ_CHECK(db.max_game_id(max_id).is_ok());
  std::size_t games = 0;
  FUZZ_CHECK(db.for_each_game(0, [&](const store::StoredGame& g) {
                 FUZZ_CHECK(g.id >= 1 && g.id <= max_id);
                 ++games;
               }).is_ok());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool quiet = [] {
    spdlog::set_level(spdlog::level::off);  // every corrupt file is logged at error level
    return true;
  }();
  (void)quiet;
  const std::filesystem::path dir =
      std::filesystem::path("/dev/shm") / ("robogame-fuzz-store-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  store::DatabaseParams params;
  params.path = (dir / "robogame.db").string();
  params.busy_timeout_ms = 0;
  {
    std::FILE* f = std::fopen(params.path.c_str(), "wb");
    FUZZ_CHECK(f != nullptr);
    FUZZ_CHECK(std::fwrite(data, 1, size, f) == size);
    FUZZ_CHECK(std::fclose(f) == 0);
  }
  const std::vector<std::uint8_t> input(data, data + size);

  std::unique_ptr<store::Database> db;
  store::OpenReport report;
  const store::Status status = store::Database::open(params, db, report);
  if (status.is_ok()) {
    FUZZ_CHECK(db != nullptr);
    check_consistent(*db);
    if (report.moved_aside) {
      FUZZ_CHECK(!report.moved_to.empty() && report.moved_to != params.path);
      FUZZ_CHECK(slurp(report.moved_to) == input);
    }
    db.reset();
    std::unique_ptr<store::Database> again;
    store::OpenReport second;
    FUZZ_CHECK(store::Database::open(params, again, second).is_ok());
    FUZZ_CHECK(again != nullptr && !second.moved_aside && second.games_marked_abandoned == 0);
    check_consistent(*again);
  } else {
    FUZZ_CHECK(db == nullptr && !status.message.empty());
    if (status.code == store::StatusCode::kUnsupported || status.code == store::StatusCode::kInvalid) {
      FUZZ_CHECK(slurp(params.path) == input);
    }
  }
  db.reset();
  std::filesystem::remove_all(dir);
  return 0;
}
