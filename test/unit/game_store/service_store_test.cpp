// The service as a process: `robogame --builtin-player` with a state folder of its own plays games in real
// time; once it has logged its first `committed game ID` it gets SIGTERM. It must exit 0, and the games in
// its file afterwards are exactly the ones it logged as committed (a game under way at the signal is
// stored as abandoned and logged too). The time bounds below only turn a hang into a failure.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string>

#include "hal/store/database.hpp"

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
  int out[2];
  ASSERT_EQ(::pipe(out), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::dup2(out[1], STDOUT_FILENO);
    ::dup2(out[1], STDERR_FILENO);
    ::close(out[0]);
    ::close(out[1]);
    ::unsetenv("JOURNAL_STREAM");
    ::unsetenv("NOTIFY_SOCKET");
    ::execl(ROBOGAME_BIN, ROBOGAME_BIN, "--config", config.c_str(), "--builtin-player", nullptr);
    ::_exit(127);
  }
  ::close(out[1]);
  std::string log;
  auto read_some = [&](int timeout_ms) {
    pollfd p{out[0], POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) {
      return true;
    }
    char buf[4096];
    const ssize_t n = ::read(out[0], buf, sizeof buf);
    if (n <= 0) {
      return false;  // end of output
    }
    log.append(buf, static_cast<std::size_t>(n));
    return true;
  };
  // Hang guard only: the first game takes about 10 s of play.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(180);
  while (committed_ids(log).empty() && std::chrono::steady_clock::now() < give_up && read_some(200)) {
  }
  ASSERT_FALSE(committed_ids(log).empty()) << log;
  {
    // The service holds the file exclusively: robogame-tool reads it through a copy the service writes on
    // request over its control socket, and the copy holds every game logged as committed so far.
    const std::set<unsigned long long> before = committed_ids(log);
    const std::string command = std::string(ROBOGAME_TOOL) + " db export " + db + " --table games --socket " +
                                (dir / "control.sock").string() + " 2>&1";
    std::FILE* pipe = ::popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string exported;
    char buf[4096];
    for (std::size_t n = 0; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) {
      exported.append(buf, n);
    }
    const int tool_status = ::pclose(pipe);
    EXPECT_TRUE(WIFEXITED(tool_status) && WEXITSTATUS(tool_status) == 0) << exported;
    for (const unsigned long long id : before) {
      EXPECT_NE(exported.find("\n" + std::to_string(id) + ","), std::string::npos)
          << "committed game " << id << " is missing from the export through the service:\n"
          << exported;
    }
    EXPECT_EQ(exported.find("database is locked"), std::string::npos) << exported;
  }
  // Into the second game (the player takes the ball 2 s into Roam, after 3 s of Avoid).
  const auto later = std::chrono::steady_clock::now() + std::chrono::seconds(7);
  while (std::chrono::steady_clock::now() < later && read_some(200)) {
  }
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  while (read_some(1000)) {
  }
  ::close(out[0]);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << log;
  EXPECT_EQ(WEXITSTATUS(status), 0) << log;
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
