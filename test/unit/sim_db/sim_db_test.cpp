// robogame-sim play --db PATH, twice on the same file (a few games each): every `committed game ID` line the
// simulator printed names a game that `robogame-tool db export PATH --table games` lists, every listed game
// was printed, and the second run starts from the case base the first one left (its "cases loaded" count is
// the number of cases the export lists after the first run).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct ProcessRun {
  int exit_code = -1;
  std::string out;  // stdout only
};

ProcessRun run(const std::string& command) {
  ProcessRun r;
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) {
    return r;
  }
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    r.out.append(buffer.data(), n);
  }
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    v.push_back(line);
  }
  return v;
}

// The ids of the `committed game ID` lines (the whole line, nothing else on it).
std::vector<unsigned long long> committed_ids(const std::string& out) {
  std::vector<unsigned long long> ids;
  for (const std::string& line : lines(out)) {
    unsigned long long id = 0;
    char rest = 0;
    if (std::sscanf(line.c_str(), "committed game %llu%c", &id, &rest) == 1) {
      ids.push_back(id);
    }
  }
  return ids;
}

// First column of a CSV export, header skipped.
std::vector<unsigned long long> first_column(const std::string& csv) {
  std::vector<unsigned long long> v;
  const std::vector<std::string> l = lines(csv);
  for (std::size_t i = 1; i < l.size(); ++i) {
    v.push_back(std::stoull(l[i].substr(0, l[i].find(','))));
  }
  return v;
}

bool consecutive_from(const std::vector<unsigned long long>& ids, unsigned long long first) {
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] != first + i) {
      return false;
    }
  }
  return true;
}

long cases_loaded(const std::string& out) {
  for (const std::string& line : lines(out)) {
    const std::size_t at = line.find(" cases loaded");
    if (line.rfind("store ", 0) == 0 && at != std::string::npos) {
      const std::size_t colon = line.rfind(": ", at);
      return std::stol(line.substr(colon + 2, at - colon - 2));
    }
  }
  return -1;
}

TEST(SimDb, TwoRunsOnOneFileKeepEveryCommittedGameAndTheCaseBase) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("robogame_sim_db_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string db = (dir / "games.db").string();
  const std::string sim = std::string(ROBOGAME_SIM) + " play --quiet --no-figures --games 2 --db " + db +
                          " --out " + (dir / "out").string();
  const std::string tool = std::string(ROBOGAME_TOOL) + " db export " + db;

  const ProcessRun first = run(sim + " --seed 3");
  ASSERT_EQ(first.exit_code, 0) << first.out;
  EXPECT_EQ(cases_loaded(first.out), 0) << first.out;
  const std::vector<unsigned long long> first_ids = committed_ids(first.out);
  // The controller's two games, numbered from 1.
  ASSERT_EQ(first_ids.size(), 2U) << first.out;
  EXPECT_TRUE(consecutive_from(first_ids, 1)) << first.out;
  const ProcessRun cases_after_first = run(tool + " --table cases");
  ASSERT_EQ(cases_after_first.exit_code, 0);
  const std::size_t stored_cases = lines(cases_after_first.out).size() - 1;
  EXPECT_GT(stored_cases, 0U);

  const ProcessRun second = run(sim + " --seed 4");
  ASSERT_EQ(second.exit_code, 0) << second.out;
  EXPECT_EQ(cases_loaded(second.out), static_cast<long>(stored_cases)) << second.out;
  const std::vector<unsigned long long> second_ids = committed_ids(second.out);
  ASSERT_EQ(second_ids.size(), 2U) << second.out;
  EXPECT_TRUE(consecutive_from(second_ids, first_ids.back() + 1)) << second.out;

  const ProcessRun games = run(tool + " --table games");
  ASSERT_EQ(games.exit_code, 0);
  std::set<unsigned long long> printed(first_ids.begin(), first_ids.end());
  printed.insert(second_ids.begin(), second_ids.end());
  const std::vector<unsigned long long> exported = first_column(games.out);
  EXPECT_EQ(std::set<unsigned long long>(exported.begin(), exported.end()), printed) << games.out;
  EXPECT_EQ(exported.size(), printed.size());
  fs::remove_all(dir);
}

std::string read_file(const fs::path& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  std::string text;
  if (f == nullptr) {
    return text;
  }
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), f)) > 0) {
    text.append(buffer.data(), n);
  }
  std::fclose(f);
  return text;
}

// A session ends when the controller has applied the last game's result, with or without a store: the
// same seed leaves the same case base either way (it used to stop at the last hand-over without --db,
// before the controller had applied that game's last period).
TEST(SimDb, SameSeedGivesTheSameCaseBaseWithAndWithoutTheStore) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("robogame_sim_same_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string sim = std::string(ROBOGAME_SIM) + " play --quiet --no-figures --games 3 --seed 4";
  const ProcessRun without = run(sim + " --out " + (dir / "without").string());
  ASSERT_EQ(without.exit_code, 0) << without.out;
  const ProcessRun with =
      run(sim + " --db " + (dir / "games.db").string() + " --out " + (dir / "with").string());
  ASSERT_EQ(with.exit_code, 0) << with.out;
  EXPECT_EQ(committed_ids(with.out).size(), 3U) << with.out;
  const std::string cases_without = read_file(dir / "without" / "play_cases.csv");
  ASSERT_GT(lines(cases_without).size(), 1U);
  EXPECT_EQ(read_file(dir / "with" / "play_cases.csv"), cases_without);
  EXPECT_EQ(read_file(dir / "with" / "play_games.csv"), read_file(dir / "without" / "play_games.csv"));
  fs::remove_all(dir);
}

}  // namespace
