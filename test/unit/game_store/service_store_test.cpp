// The service as a process: `robogame --builtin-player` with a state folder of its own plays games in real
// time; once it has logged its first `committed game ID` it gets SIGTERM. It must exit 0, and the games in
// its file afterwards are exactly the ones it logged as committed (a game under way at the signal is
// stored as abandoned and logged too). The time bounds below only turn a hang into a failure.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string>

#include "hal/store/database.hpp"
#include "test/support/child_process.hpp"

namespace {

namespace fs = std::filesystem;

std::set<unsigned long long> committed_ids(const std::string& log) {
  std::set<unsigned long long> ids;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    const std::size_t at = line.find("committed game ");
    if (at != std::string::npos) {
      ids.insert(std::stoull(line.substr(at + 15)));
    }
  }
  return ids;
}

TEST(ServiceStore, SigtermCommitsEverythingAndTheFileHoldsExactlyTheLoggedGames) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("robogame_service_store_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string db = (dir / "robogame.db").string();
  const std::string config = (dir / "robogame.toml").string();
  {
    std::ofstream f(config);
    f << "[store]\npath = \"" << db << "\"\n[control]\nsocket = \"" << (dir / "control.sock").string()
      << "\"\n[loop]\nhealth_interval_s = 5\n";
  }
  robogame::testing::ChildProcess service({ROBOGAME_BIN, "--config", config, "--builtin-player"});
  ASSERT_GT(service.pid(), 0);
  // Hang guard only: the first game takes about 10 s of play.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(180);
  while (committed_ids(service.log()).empty() && std::chrono::steady_clock::now() < give_up &&
         service.read_some(200)) {
  }
  ASSERT_FALSE(committed_ids(service.log()).empty()) << service.log();
  {
    // The service holds the file exclusively: robogame-tool reads it through a copy the service writes on
    // request over its control socket, and the copy holds every game logged as committed so far.
    const std::set<unsigned long long> before = committed_ids(service.log());
    const robogame::testing::ChildOutcome tool = robogame::testing::run_child(
        {ROBOGAME_TOOL, "db", "export", db, "--table", "games", "--socket", (dir / "control.sock").string()});
    const std::string& exported = tool.log;
    EXPECT_EQ(tool.code, 0) << exported;
    for (const unsigned long long id : before) {
      EXPECT_NE(exported.find("\n" + std::to_string(id) + ","), std::string::npos)
          << "committed game " << id << " is missing from the export through the service:\n"
          << exported;
    }
    EXPECT_EQ(exported.find("database is locked"), std::string::npos) << exported;
  }
  // Into the second game (the player takes the ball 2 s into Roam, after 3 s of Avoid).
  const auto later = std::chrono::steady_clock::now() + std::chrono::seconds(7);
  while (std::chrono::steady_clock::now() < later && service.read_some(200)) {
  }
  ASSERT_EQ(::kill(service.pid(), SIGTERM), 0);
  const int code = service.wait_exit(std::chrono::seconds(120));
  const std::string& log = service.log();
  EXPECT_EQ(code, 0) << log;
  EXPECT_NE(log.find("store: closed:"), std::string::npos) << log;

  const std::set<unsigned long long> logged = committed_ids(log);
  std::unique_ptr<robogame::store::Database> file;
  const robogame::store::Status s = robogame::store::Database::open_read_only(db, file);
  ASSERT_TRUE(s.is_ok()) << s.message;
  std::set<unsigned long long> stored;
  ASSERT_TRUE(
      file->for_each_game(0, [&](const robogame::store::StoredGame& g) { stored.insert(g.id); }).is_ok());
  EXPECT_EQ(stored, logged) << log;
  EXPECT_GE(stored.size(), 2U) << "the first game and the one cut short by the signal";
  fs::remove_all(dir);
}

}  // namespace
