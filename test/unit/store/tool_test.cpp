// robogame-tool db against databases written by the store: exit codes, CSV headers and ids, the report's
// numbers, and the figure.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "hal/store/store.hpp"
#include "test/unit/store/store_fixture.hpp"

namespace robogame::store {
namespace {

using testing::TempDir;

struct ToolRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

ToolRun run_tool(const std::string& arguments) {
  const std::string command = std::string(ROBOGAME_TOOL) + " " + arguments + " 2>&1";
  ToolRun run;
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) {
    return run;
  }
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    run.output.append(buffer.data(), n);
  }
  const int status = ::pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

// The start of game `id`'s row of player `player` in a games export. Built by appending: GCC 12 at -O3
// reports a false -Wrestrict for `"\n" + std::to_string(id)`.
std::string export_row_start(GameId id, int player) {
  std::string row = "\n";
  row += std::to_string(id);
  row += ',';
  row += std::to_string(player);
  row += ',';
  return row;
}

// Three games of player 4 (results by id: see play_game) and one of player 8.
std::vector<GameId> make_database(const std::string& path) {
  Status status;
  OpenReport report;
  StoreParams params;
  params.database.path = path;
  auto store = Store::open(params, status, report);
  EXPECT_TRUE(status.is_ok()) << status.message;
  store->start();
  PlayerRecord player;
  player.id = 4;
  std::snprintf(player.name, sizeof player.name, "Hedwig");
  store->submit_player(player);
  std::vector<GameId> ids;
  testing::GameShape shape;
  for (int i = 0; i < 3; ++i) {
    ids.push_back(testing::play_game(*store, 4, shape));
  }
  testing::play_game(*store, 8, shape);
  EXPECT_TRUE(store->wait_idle(std::chrono::seconds(30)));
  return ids;
}

TEST(DbTool, CheckSaysSoundOrNamesTheProblem) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  make_database(path);
  const ToolRun good = run_tool("db check " + path);
  EXPECT_EQ(good.exit_code, 0) << good.output;
  EXPECT_NE(good.output.find("sound"), std::string::npos) << good.output;

  const std::string damaged = dir.file("damaged.db");
  std::filesystem::copy_file(path, damaged);
  std::filesystem::resize_file(damaged, std::filesystem::file_size(path) / 2);
  const ToolRun bad = run_tool("db check " + damaged);
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_NE(bad.output.find("malformed"), std::string::npos) << bad.output;

  const ToolRun missing = run_tool("db check " + dir.file("nothing.db"));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.output.find("no such file"), std::string::npos) << missing.output;
  EXPECT_EQ(run_tool("db").exit_code, 2);
  EXPECT_EQ(run_tool("db export " + path + " --table nope").exit_code, 2);
}

TEST(DbTool, ExportWritesCsvWithHeaderAndGameIds) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  const std::vector<GameId> ids = make_database(path);
  const ToolRun games = run_tool("db export " + path + " --table games");
  ASSERT_EQ(games.exit_code, 0) << games.output;
  EXPECT_EQ(games.output.rfind("id,player,start_wall_ns,end_wall_ns,duration_s,result,", 0), 0U)
      << games.output;
  for (GameId id : ids) {
    EXPECT_NE(games.output.find(export_row_start(id, 4)), std::string::npos) << games.output;
  }
  const ToolRun cases = run_tool("db export " + path + " --table cases");
  ASSERT_EQ(cases.exit_code, 0) << cases.output;
  EXPECT_EQ(cases.output.rfind("player,id,x,y,heading,psi,visits,updated_ns,updated_wall_ns\n", 0), 0U);
  EXPECT_NE(cases.output.find("\n8,"), std::string::npos);
}

TEST(DbTool, StatsAndReportGiveTheCaregiversNumbers) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  const std::vector<GameId> ids = make_database(path);
  const ToolRun stats = run_tool("db stats " + path);
  ASSERT_EQ(stats.exit_code, 0) << stats.output;
  EXPECT_NE(stats.output.find("Hedwig"), std::string::npos) << stats.output;
  EXPECT_NE(stats.output.find("mean PSI"), std::string::npos) << stats.output;

  const std::string figure = dir.file("report.png");
  const ToolRun report = run_tool("db report " + path + " --player 4 --figure " + figure);
  ASSERT_EQ(report.exit_code, 0) << report.output;
  std::size_t won = 0;
  for (GameId id : ids) {
    won += id % 3 == 0 ? 0 : 1;
  }
  EXPECT_NE(report.output.find("games played:     3 (won " + std::to_string(won) + ", lost " +
                               std::to_string(3 - won) + ", abandoned 0)"),
            std::string::npos)
      << report.output;
  EXPECT_NE(report.output.find("active minutes:   14.8"), std::string::npos) << report.output;  // 3 x 295 s
  EXPECT_NE(report.output.find("distance walked:"), std::string::npos);
  EXPECT_NE(report.output.find("first game 0.70"), std::string::npos) << report.output;
  std::ifstream png(figure, std::ios::binary);
  std::array<char, 4> magic{};
  png.read(magic.data(), magic.size());
  EXPECT_EQ(std::string(magic.data() + 1, 3), "PNG");
  EXPECT_EQ(run_tool("db report " + path).exit_code, 2);
}

// Issue 19, case 12: stats on an empty file printed "mean PSI nan".
TEST(DbTool, StatsOnAnEmptyDatabaseSaysThereIsNoPsiYet) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  {
    Status status;
    OpenReport report;
    StoreParams params;
    params.database.path = path;
    auto store = Store::open(params, status, report);
    ASSERT_TRUE(status.is_ok()) << status.message;
  }
  const ToolRun stats = run_tool("db stats " + path);
  ASSERT_EQ(stats.exit_code, 0) << stats.output;
  EXPECT_EQ(stats.output.find("nan"), std::string::npos) << stats.output;
  EXPECT_NE(stats.output.find("all: 0 cases, no PSI yet, 0 games"), std::string::npos) << stats.output;
}

// Issue 19, case 12: player 0 is the unknown player (no operator set one), and its games were refused
// with "--player needs a positive integer id".
TEST(DbTool, ReportForPlayerZeroCoversTheUnknownPlayersGamesOnly) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  {
    Status status;
    OpenReport report;
    StoreParams params;
    params.database.path = path;
    auto store = Store::open(params, status, report);
    ASSERT_TRUE(status.is_ok()) << status.message;
    store->start();
    testing::GameShape shape;
    shape.path_samples = 20;
    testing::play_game(*store, 0, shape);
    testing::play_game(*store, 0, shape);
    testing::play_game(*store, 3, shape);
    ASSERT_TRUE(store->wait_idle(std::chrono::seconds(30)));
  }
  const ToolRun report = run_tool("db report " + path + " --player 0");
  ASSERT_EQ(report.exit_code, 0) << report.output;
  EXPECT_NE(report.output.find("Session report for player 0"), std::string::npos) << report.output;
  EXPECT_NE(report.output.find("games played:     2 ("), std::string::npos) << report.output;
  EXPECT_EQ(run_tool("db report " + path + " --player x").exit_code, 2);
}

// Issue 19, case 12: a figure script that fails printed Python's whole traceback and "status 256"; now one
// line says which figure, why (the exception's own line) and how the script ended.
TEST(DbTool, AFailingFigureIsOneLineNamingTheCause) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  make_database(path);
  const std::string script = dir.file("broken.py");
  {
    std::ofstream out(script);
    out << "import sys\n\ndef draw():\n    raise RuntimeError('no display for the figure')\n\ndraw()\n";
  }
  const std::string figure = dir.file("report.png");
  const ToolRun report =
      run_tool("db report " + path + " --player 4 --figure " + figure + " --script " + script);
  EXPECT_EQ(report.exit_code, 3) << report.output;
  EXPECT_EQ(report.output.find("Traceback"), std::string::npos) << report.output;
  EXPECT_EQ(report.output.find("status 256"), std::string::npos) << report.output;
  std::size_t error_lines = 0;
  std::istringstream lines(report.output);
  for (std::string line; std::getline(lines, line);) {
    error_lines += line.rfind("robogame-tool db report:", 0) == 0 ? 1 : 0;
  }
  EXPECT_EQ(error_lines, 1U) << report.output;
  EXPECT_NE(
      report.output.find("the figure " + figure + " was not drawn: RuntimeError: no display for the figure"),
      std::string::npos)
      << report.output;
  EXPECT_NE(report.output.find("exit code 1"), std::string::npos) << report.output;
  EXPECT_FALSE(std::filesystem::exists(figure));
}

// While a store has the file, the tool cannot open it (SQLite's exclusive locking) and asks the service for
// a copy over its control socket. With no service answering there, every command ends at once with one
// line saying what holds the file and how to get the answer: never "database is locked", never a hang.
TEST(DbTool, ALiveFileWithoutAReachableServiceGetsOneLineSayingHowToReadIt) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  StoreParams params;
  params.database.path = path;
  Status status;
  OpenReport report;
  auto store = Store::open(params, status, report);
  ASSERT_TRUE(status.is_ok()) << status.message;
  store->start();
  testing::play_game(*store, 1, testing::GameShape{});
  ASSERT_TRUE(store->wait_idle(std::chrono::seconds(30)));
  const std::string socket = dir.file("control.sock");  // nobody listens there
  for (const std::string command : {"check", "stats", "export", "report"}) {
    const std::string extra = command == "export"   ? " --table games"
                              : command == "report" ? " --player 1"
                                                    : "";
    const auto begun = std::chrono::steady_clock::now();
    const ToolRun run = run_tool("db " + command + " " + path + extra + " --socket " + socket);
    EXPECT_LT(std::chrono::steady_clock::now() - begun, std::chrono::seconds(10)) << command;  // a hang guard
    EXPECT_EQ(run.exit_code, 1) << command << ": " << run.output;
    EXPECT_EQ(std::count(run.output.begin(), run.output.end(), '\n'), 1) << command << ": " << run.output;
    EXPECT_NE(run.output.find("in use by a running service"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find(socket), std::string::npos) << run.output;
    EXPECT_EQ(run.output.find("database is locked"), std::string::npos) << run.output;
  }
  store.reset();  // the service stopped: the tool reads the file itself
  const ToolRun check = run_tool("db check " + path + " --socket " + socket);
  EXPECT_EQ(check.exit_code, 0) << check.output;
}

}  // namespace
}  // namespace robogame::store
