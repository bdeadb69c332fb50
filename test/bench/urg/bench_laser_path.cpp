// The laser receive path measured end to end: a URG-04LX emulator in a child process (so that only the
// driver's process is measured), the production driver in this one, over a pty through libserialport.
//   bench_laser_path [--scans N] [--unplugged-seconds S]
// Prints scans, system calls per scan (counted by the driver and this loop), CPU time per second while
// streaming and while unplugged, wake-ups while unplugged. The per-scan work is in receive_once(), which
// scripts/bench-laser gives to callgrind's --toggle-collect.

#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "app/cli/cli.hpp"
#include "app/robogame-rig/emulators/urg/urg_emulator.hpp"
#include "hal/urg/urg_driver.hpp"

namespace {

using namespace std::chrono_literals;
namespace urg = robogame::hal::urg;
namespace core = robogame::core;

core::TimePoint host_now() {
  return core::time_from_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                std::chrono::steady_clock::now().time_since_epoch())
                                .count());
}

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

std::uint64_t loop_polls = 0;

// One wake-up of the main loop: wait on the driver's fd until its deadline, then let it work. Returns true
// when a scan came out.
__attribute__((noinline)) bool receive_once(urg::UrgDriver& d) {
  const core::TimePoint now = host_now();
  const auto wait_ms = std::max<std::int64_t>(
      0, std::chrono::duration_cast<std::chrono::milliseconds>(d.next_deadline() - now).count() + 1);
  short revents = urg::UrgDriver::kNoEvents;
  ++loop_polls;
  if (d.fd() >= 0) {
    pollfd p{d.fd(), POLLIN, 0};
    revents =
        ::poll(&p, 1, static_cast<int>(std::min<std::int64_t>(wait_ms, 1000))) > 0 ? p.revents : short{0};
  } else {
    ::poll(nullptr, 0, static_cast<int>(std::min<std::int64_t>(wait_ms, 1000)));
  }
  return d.poll(host_now(), revents).status == urg::PollStatus::kScan;
}

int run_child(const std::string& link, int command_fd) {
  robogame::rig::UrgEmulatorParams p;
  p.link_path = link;
  robogame::rig::UrgEmulator emu(p, [](std::uint32_t ts, std::span<std::uint32_t> r) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      r[i] = static_cast<std::uint32_t>(400 + (i * 7 + ts / 100) % 5000);
    }
  });
  if (!emu.start()) {
    std::fprintf(stderr, "emulator: %s\n", emu.error().c_str());
    return 1;
  }
  char c = 0;
  while (::read(command_fd, &c, 1) == 1) {
    if (c == 'u') {
      emu.unplug();
    } else if (c == 'r') {
      emu.replug();
    } else if (c == 'q') {
      break;
    }
  }
  emu.stop();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int scans = 300;
  double unplugged_s = 5.0;
  CLI::App app("The URG-04LX driver against the emulator over a pty: system calls per scan, reconnect time.",
               "bench_laser_path");
  robogame::cli::configure(app);
  app.add_option("--scans", scans, "scans to read (default 300)")
      ->option_text("N")
      ->transform(robogame::cli::integer_in(1, 1'000'000));
  app.add_option("--unplugged-seconds", unplugged_s, "how long the laser stays unplugged (default 5)")
      ->option_text("S")
      ->check(robogame::cli::number_in(0.0, 3600.0, "a number of seconds"));
  if (auto code = robogame::cli::parse(app, argc, argv)) {
    return *code;
  }
  char dir[] = "/tmp/benchurgXXXXXX";
  if (::mkdtemp(dir) == nullptr) {
    std::perror("mkdtemp");
    return 1;
  }
  const std::string link = std::string(dir) + "/urg0";
  int pipefd[2];
  if (::pipe(pipefd) != 0) {
    return 1;
  }
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(pipefd[1]);
    ::_exit(run_child(link, pipefd[0]));
  }
  ::close(pipefd[0]);
  auto command = [&](char c) { [[maybe_unused]] auto n = ::write(pipefd[1], &c, 1); };

  urg::UrgParams params;
  params.device = link;
  urg::UrgDriver driver(params);
  // Connect and take the first scan (not measured).
  const core::TimePoint give_up = host_now() + 10s;
  while (driver.counters().scans == 0 && host_now() < give_up) {
    receive_once(driver);
  }
  if (driver.counters().scans == 0) {
    std::fprintf(stderr, "no scan: state %s, fault %s, %s\n",
                 std::string(urg::to_string(driver.state())).c_str(),
                 std::string(urg::to_string(driver.last_fault())).c_str(), driver.last_error().c_str());
    command('q');
    ::waitpid(child, nullptr, 0);
    return 1;
  }
  // Streaming.
  const std::uint64_t scans0 = driver.counters().scans;
  const std::uint64_t sys0 = driver.syscalls() + loop_polls;
  const std::uint64_t reads0 = driver.counters().reads;
  const double cpu0 = cpu_seconds();
  const core::TimePoint t0 = host_now();
  while (driver.counters().scans - scans0 < static_cast<std::uint64_t>(scans)) {
    receive_once(driver);
  }
  const double stream_wall = core::to_seconds(host_now() - t0);
  const double stream_cpu = cpu_seconds() - cpu0;
  const double n = static_cast<double>(driver.counters().scans - scans0);
  std::printf(
      "streaming: %.0f scans in %.2f s; syscalls/scan %.2f (reads/scan %.2f); CPU %.3f ms per s "
      "(%.1f us per scan); checksum errors %llu\n",
      n, stream_wall, static_cast<double>(driver.syscalls() + loop_polls - sys0) / n,
      static_cast<double>(driver.counters().reads - reads0) / n, stream_cpu / stream_wall * 1e3,
      stream_cpu / n * 1e6, static_cast<unsigned long long>(driver.counters().checksum_errors));
  if (unplugged_s > 0) {
    command('u');
    while (driver.streaming()) {
      receive_once(driver);
    }
    const std::uint64_t polls0 = loop_polls;
    const std::uint64_t dsys0 = driver.syscalls();
    const double ucpu0 = cpu_seconds();
    const core::TimePoint u0 = host_now();
    while (core::to_seconds(host_now() - u0) < unplugged_s) {
      receive_once(driver);
    }
    const double u_wall = core::to_seconds(host_now() - u0);
    const double u_cpu = cpu_seconds() - ucpu0;
    std::printf("unplugged: %.2f s; wake-ups %llu; driver syscalls %llu; CPU %.3f ms per s\n", u_wall,
                static_cast<unsigned long long>(loop_polls - polls0),
                static_cast<unsigned long long>(driver.syscalls() - dsys0), u_cpu / u_wall * 1e3);
    command('r');
    const core::TimePoint r0 = host_now();
    const std::uint64_t s0 = driver.counters().scans;
    while (driver.counters().scans == s0 && host_now() < r0 + 10s) {
      receive_once(driver);
    }
    std::printf("replug: first scan after %.0f ms\n", core::to_seconds(host_now() - r0) * 1e3);
  }
  command('q');
  ::waitpid(child, nullptr, 0);
  ::rmdir(dir);
  return 0;
}
