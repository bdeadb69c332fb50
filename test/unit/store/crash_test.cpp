// kill -9 loop: a child process stores games and reports every acknowledged commit on a pipe; the parent
// SIGKILLs it at a random moment, and after every kill opens the file as the service would (integrity check,
// never moved aside) and checks that each game acknowledged so far is there.
//
// The child is a fork of this test process, without exec: what is tested is what a SIGKILL leaves in the
// file, and a fresh exec of an ASan binary costs more than everything else in a cycle. The forked child runs
// the production path (Store::open with its start-up checks, the writer thread, the commits) in a process of
// its own that the kernel kills outright; the parent holds no SQLite connection while a child runs.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <set>
#include <string>

#include "test/unit/store/store_fixture.hpp"
#include "test/unit/store/verify.hpp"

namespace robogame::store {
namespace {

using Clock = std::chrono::steady_clock;

// Writes all of `line` to `fd` (one write: lines are far shorter than PIPE_BUF, so they never interleave).
// Ends the process when the pipe is gone: the parent has stopped listening.
void send_line(int fd, const char* line, int length) {
  if (::write(fd, line, static_cast<std::size_t>(length)) != length) {
    std::_Exit(3);
  }
}

// The child: opens the store as the service does, writes "R\n" once Store::open returned (ready), then plays
// games until it is killed, writing "G <id>\n" from the durability callback. Never returns.
// The shape and player of the games a child with this seed plays.
testing::GameShape child_shape(std::uint64_t seed) {
  testing::GameShape shape;
  shape.path_samples = 20 + static_cast<std::uint32_t>(seed % 60);
  shape.evaluation_periods = 1 + static_cast<std::uint32_t>((seed / 2) % 4);
  shape.removals_per_period = 2;
  return shape;
}
cbr::PlayerId child_player(std::uint64_t seed) {
  return static_cast<cbr::PlayerId>(1 + seed % 3);
}

[[noreturn]] void run_child(const std::string& db, std::uint64_t seed, int ack_fd) {
  spdlog::set_level(spdlog::level::warn);  // the interrupted-game notice at every start is expected here
  StoreParams params;
  params.database.path = db;
  // Every other cycle checkpoints every 40 WAL pages (every game or two) instead of every 1000, so that
  // kills also land inside checkpoints, not only inside commits.
  if (seed % 2 == 0) {
    params.database.wal_autocheckpoint_pages = 40;
  }
  params.on_game_durable = [ack_fd](GameId id) {
    char line[32];
    const int n = std::snprintf(line, sizeof line, "G %llu\n", static_cast<unsigned long long>(id));
    send_line(ack_fd, line, n);
  };
  Status status;
  OpenReport report;
  auto store = Store::open(params, status, report);
  if (!status.is_ok() || report.moved_aside) {
    std::fprintf(stderr, "crash child: start-up problem: %s %s\n", status.message.c_str(),
                 report.problem.c_str());
    std::_Exit(1);
  }
  send_line(ack_fd, "R\n", 2);
  store->start();
  const testing::GameShape shape = child_shape(seed);
  for (;;) {
    testing::play_game(*store, child_player(seed), shape, seed);
  }
}

struct Child {
  pid_t pid = -1;
  int out = -1;
};

Child spawn(const std::string& db, std::uint64_t seed) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    return {};
  }
  std::fflush(nullptr);  // nothing buffered in the parent is written twice
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    run_child(db, seed, fds[1]);
  }
  ::close(fds[1]);
  if (pid < 0) {
    ::close(fds[0]);
    return {};
  }
  return {pid, fds[0]};
}

// What the child has said so far.
struct ChildOutput {
  std::string pending;  // an incomplete last line
  bool ready = false;   // "R" seen: Store::open returned
  std::set<GameId> acked;
  bool closed = false;  // end of file: the child is gone

  void take(const char* data, std::size_t n) {
    pending.append(data, n);
    std::size_t start = 0;
    for (std::size_t end = pending.find('\n'); end != std::string::npos; end = pending.find('\n', start)) {
      const std::string line = pending.substr(start, end - start);
      start = end + 1;
      unsigned long long id = 0;
      if (line == "R") {
        ready = true;
      } else if (std::sscanf(line.c_str(), "G %llu", &id) == 1) {
        acked.insert(id);
      }
    }
    pending.erase(0, start);
  }
};

// Reads from the child until `done()` holds, the pipe closes or `deadline` passes. Returns whether done()
// held.
template <typename Done>
bool read_until(int fd, ChildOutput& out, Clock::time_point deadline, Done done) {
  char chunk[4096];
  while (!done() && !out.closed) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) {
      return false;
    }
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left) + 1) <= 0) {
      continue;
    }
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n <= 0) {
      out.closed = true;
    } else {
      out.take(chunk, static_cast<std::size_t>(n));
    }
  }
  return done();
}

void sleep_us(std::int64_t us) {
  timespec t{static_cast<time_t>(us / 1'000'000), static_cast<long>((us % 1'000'000) * 1000)};
  while (::clock_nanosleep(CLOCK_MONOTONIC, 0, &t, &t) == EINTR) {
  }
}

// The cycles so far: the seed of each and the first game id its child used (the stored games' largest id
// + 1 when it started: ids of games that left no row are used again by the next child).
struct CycleGames {
  GameId first_id = 0;
  std::uint64_t seed = 0;
};

// Replays every period the file says was committed (its PSI rows: a period's PSI sample, case updates and
// removals are one transaction) from an empty base, and expects the file's cases to be exactly that base:
// a kill at any instant leaves the base of the last committed period, never a part of one.
void expect_case_base_of_committed_periods(const std::string& path, const std::vector<CycleGames>& cycles) {
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::open_read_only(path, db).is_ok());
  std::map<std::pair<cbr::CaseId, cbr::PlayerId>, CaseUpdate> expected;  // by (id, player)
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db->handle(), "SELECT game, period FROM psi_history ORDER BY game, period", -1,
                               &st, nullptr),
            SQLITE_OK);
  std::vector<CaseUpdate> updates;
  std::vector<cbr::CaseId> removed;
  while (sqlite3_step(st) == SQLITE_ROW) {
    const auto game = static_cast<GameId>(sqlite3_column_int64(st, 0));
    const auto period = static_cast<std::uint32_t>(sqlite3_column_int64(st, 1));
    auto cycle = std::upper_bound(cycles.begin(), cycles.end(), game,
                                  [](GameId g, const CycleGames& c) { return g < c.first_id; });
    ASSERT_NE(cycle, cycles.begin()) << "game " << game;
    const std::uint64_t seed = std::prev(cycle)->seed;
    const cbr::PlayerId player = child_player(seed);
    testing::period_changes(player, child_shape(seed), seed, game, period, updates, removed);
    for (const cbr::CaseId id : removed) {
      // A removal names the id only, and removes it for every player (the store's rule: in a real case
      // base ids are unique; these children reuse them across players).
      expected.erase(expected.lower_bound({id, 0}), expected.upper_bound({id, UINT32_MAX}));
    }
    for (const CaseUpdate& u : updates) {
      expected[std::pair{u.value.id, u.value.player}] = u;
    }
  }
  sqlite3_finalize(st);
  std::size_t matching = 0;
  std::size_t found = 0;
  ASSERT_TRUE(db->for_each_case([&](const CaseUpdate& u) {
                  ++found;
                  const auto it = expected.find(std::pair{u.value.id, u.value.player});
                  if (it != expected.end() && it->second.value.visits == u.value.visits &&
                      it->second.value.updated_ns == u.value.updated_ns &&
                      it->second.value.psi == u.value.psi && it->second.wall_ns == u.wall_ns) {
                    ++matching;
                  }
                }).is_ok());
  EXPECT_EQ(found, expected.size());
  EXPECT_EQ(matching, expected.size()) << "cases that differ from the base of the committed periods";
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

TEST(CrashLoop, KillNineAtRandomMomentsLosesNoAcknowledgedGame) {
  constexpr int kCycles = 200;
  // Mid-play kills come a random time after the child's first acknowledgement, up to this (a game of the
  // child takes about 1 to 3 ms, a transaction a fraction of that: the kill lands at any phase).
  constexpr std::int64_t kMidPlayWindowUs = 12'000;
  // A hang guard, not a speed limit: a child that says nothing for this long is broken.
  constexpr auto kChildSilence = std::chrono::seconds(60);
  // A kill -9 does not lose the kernel's page cache, so this test needs no real disk: tmpfs (no fsync cost)
  // keeps the loop short. Power loss is the power-cut test's business (fault_test.cpp).
  testing::TempDir dir(::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : nullptr);
  const std::string db = dir.file("game.db");
  std::mt19937_64 rng(20261213);
  std::set<GameId> acked;
  std::size_t stored = 0;
  std::vector<CycleGames> cycles;
  GameId max_stored_id = 0;
  int killed_running = 0;
  int startup_kills = 0;
  double verify_seconds = 0.0;
  double startup_seconds = 0.0;  // fork to "R" (Store::open returned), over the mid-play cycles
  int startups_timed = 0;
  std::int64_t startup_estimate_us = 5'000;  // the last start-up's duration: start-up kills aim inside it
  const auto start = Clock::now();
  for (int cycle = 0; cycle < kCycles; ++cycle) {
    SCOPED_TRACE("cycle " + std::to_string(cycle));
    const auto spawned = Clock::now();
    const std::uint64_t seed = rng();
    cycles.push_back({max_stored_id + 1, seed});
    Child child = spawn(db, seed);
    ASSERT_GT(child.pid, 0);
    ChildOutput out;
    if (rng() % 5 == 0) {
      // Somewhere in start-up: opening, WAL recovery, the checks, marking interrupted games abandoned.
      ++startup_kills;
      sleep_us(
          static_cast<std::int64_t>(rng() % static_cast<std::uint64_t>(startup_estimate_us * 5 / 4 + 1)));
    } else {
      // Mid-play: after the first acknowledged game, at a random phase of the next transactions.
      bool timed_startup = false;
      const bool acked_once = read_until(child.out, out, Clock::now() + kChildSilence, [&] {
        if (out.ready && !timed_startup) {
          timed_startup = true;
          const auto us = std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - spawned);
          startup_estimate_us = us.count();
          startup_seconds += 1e-6 * static_cast<double>(us.count());
          ++startups_timed;
        }
        return !out.acked.empty();
      });
      if (!acked_once) {
        ::kill(child.pid, SIGKILL);
        ::waitpid(child.pid, nullptr, 0);
        FAIL() << "the child acknowledged no game (ready: " << out.ready << ", ended: " << out.closed << ")";
      }
      sleep_us(static_cast<std::int64_t>(rng() % kMidPlayWindowUs));
    }
    int status = 0;
    if (::waitpid(child.pid, &status, WNOHANG) == 0) {
      ::kill(child.pid, SIGKILL);
      ++killed_running;
    }
    // Acknowledgements written before the kill are still in the pipe.
    read_until(child.out, out, Clock::now() + kChildSilence, [] { return false; });
    ::close(child.out);
    ::waitpid(child.pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "the child ended by itself (status " << status << ")";
    acked.insert(out.acked.begin(), out.acked.end());
    const auto verify_start = Clock::now();
    stored = testing::expect_acknowledged_present(db, acked, &out.acked, &max_stored_id);
    expect_case_base_of_committed_periods(db, cycles);
    verify_seconds += seconds_since(verify_start);
    if (::testing::Test::HasFailure()) {
      break;
    }
  }
  const double seconds = seconds_since(start);
  std::printf(
      "kill -9 loop: %d cycles (%d killed while running, %d of them in start-up) in %.1f s = %.0f ms per"
      " cycle (child start-up to ready %.0f ms, parent's check %.0f ms); %zu games acknowledged, %zu stored,"
      " 0 acknowledged games lost\n",
      kCycles, killed_running, startup_kills, seconds, 1000.0 * seconds / kCycles,
      startups_timed > 0 ? 1000.0 * startup_seconds / startups_timed : 0.0, 1000.0 * verify_seconds / kCycles,
      acked.size(), stored);
  EXPECT_EQ(killed_running, kCycles);
  EXPECT_GT(acked.size(), static_cast<std::size_t>(kCycles));  // the kills came mid-play, not before it
}

}  // namespace
}  // namespace robogame::store
