// kill -9 loop: a child stores games and reports every acknowledged commit on a pipe; the parent kills it at
// a random moment, restarts it, and checks after every kill that each acknowledged game is there and that the
// file passes the integrity check without being moved aside.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include "test/unit/store/store_fixture.hpp"
#include "test/unit/store/verify.hpp"

namespace robogame::store {
namespace {

struct Child {
  pid_t pid = -1;
  int out = -1;
};

Child spawn(const std::string& db, std::uint64_t seed) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    return {};
  }
  const std::string seed_text = std::to_string(seed);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fds[1], STDOUT_FILENO);
    const char* argv[] = {STORE_CRASH_CHILD, db.c_str(), seed_text.c_str(), nullptr};
    ::execv(STORE_CRASH_CHILD, const_cast<char* const*>(argv));
    ::_exit(127);
  }
  ::close(fds[1]);
  return {pid, fds[0]};
}

// Reads whatever the child wrote, waiting at most `timeout_ms` for more (-1: until end of file).
void read_acks(int fd, int timeout_ms, std::string& buffer) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  char chunk[512];
  for (;;) {
    int wait_ms = -1;
    if (timeout_ms >= 0) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) {
        return;
      }
      wait_ms = static_cast<int>(left.count());
    }
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, wait_ms) <= 0) {
      return;
    }
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n <= 0) {
      return;
    }
    buffer.append(chunk, static_cast<std::size_t>(n));
  }
}

void parse_acks(const std::string& buffer, std::set<GameId>& acked) {
  std::istringstream lines(buffer);
  std::string tag;
  unsigned long long id = 0;
  while (lines >> tag >> id) {
    if (tag == "G") {
      acked.insert(id);
    }
  }
}

TEST(CrashLoop, KillNineAtRandomMomentsLosesNoAcknowledgedGame) {
  constexpr int kCycles = 200;
  // A kill -9 does not lose the kernel's page cache, so this test needs no real disk: tmpfs (no fsync cost)
  // keeps the loop short. Power loss is the power-cut test's business (fault_test.cpp).
  testing::TempDir dir(::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : nullptr);
  const std::string db = dir.file("game.db");
  std::mt19937_64 rng(20261213);
  std::set<GameId> acked;
  std::size_t stored = 0;
  int killed_running = 0;
  double verify_seconds = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (int cycle = 0; cycle < kCycles; ++cycle) {
    Child child = spawn(db, rng());
    ASSERT_GT(child.pid, 0);
    std::string buffer;
    if (rng() % 5 == 0) {
      // Somewhere in start-up (open, checks, marking interrupted games) or the first game.
      read_acks(child.out, static_cast<int>(rng() % 300), buffer);
    } else {
      // Mid-play: after the first acknowledged game, at a random phase of the next transactions.
      const std::size_t wanted = 1;
      std::set<GameId> seen;
      for (int waited = 0; seen.size() < wanted && waited < 100; ++waited) {
        read_acks(child.out, 20, buffer);
        seen.clear();
        parse_acks(buffer, seen);
      }
      read_acks(child.out, static_cast<int>(rng() % 80), buffer);
    }
    int status = 0;
    if (::waitpid(child.pid, &status, WNOHANG) == 0) {
      ::kill(child.pid, SIGKILL);
      ++killed_running;
    }
    read_acks(child.out, -1, buffer);  // acknowledgements written before the kill are still in the pipe
    ::close(child.out);
    ::waitpid(child.pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "cycle " << cycle << ": the child ended by itself (status " << status << ")";
    std::set<GameId> new_acks;
    parse_acks(buffer, new_acks);
    acked.insert(new_acks.begin(), new_acks.end());
    SCOPED_TRACE("after kill " + std::to_string(cycle));
    const auto verify_start = std::chrono::steady_clock::now();
    stored = testing::expect_acknowledged_present(db, acked, &new_acks);
    verify_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - verify_start).count();
    if (::testing::Test::HasFailure()) {
      break;
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "kill -9 loop: %d cycles (%d killed while running) in %.1f s (%.1f s of it checking), %zu games"
      " acknowledged, %zu stored, 0 acknowledged games lost\n",
      kCycles, killed_running, seconds, verify_seconds, acked.size(), stored);
  EXPECT_EQ(killed_running, kCycles);
  EXPECT_GT(acked.size(), static_cast<std::size_t>(kCycles));  // the kills came mid-play, not before it
}

}  // namespace
}  // namespace robogame::store
