#include "app/process/ignored_signals.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>

namespace robogame::process {
namespace {

constexpr int kSignals[] = {SIGHUP, SIGUSR1, SIGUSR2};
constexpr unsigned char kStopByte = 0;  // no signal has number 0

std::atomic<int> g_report_fd{-1};

static_assert(std::atomic<int>::is_always_lock_free, "read from a signal handler");

// Only write(2): async-signal-safe. The write end is non-blocking, so a flood of signals drops reports
// instead of blocking the thread the signal interrupted.
void on_ignored_signal(int signal) {
  const int saved_errno = errno;
  const int fd = g_report_fd.load();
  if (fd >= 0) {
    const auto byte = static_cast<unsigned char>(signal);
    [[maybe_unused]] const ssize_t n = ::write(fd, &byte, 1);
  }
  errno = saved_errno;
}

void set_action(void (*handler)(int)) {
  struct sigaction sa {};
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // ignored signals should not interrupt anybody's system calls
  for (const int signal : kSignals) {
    sigaction(signal, &sa, nullptr);
  }
}

}  // namespace

IgnoredSignals::IgnoredSignals(std::function<void(int)> report) : report_(std::move(report)) {
  if (::pipe2(pipe_, O_CLOEXEC) == 0) {
    ::fcntl(pipe_[1], F_SETFL, O_NONBLOCK);
    g_report_fd.store(pipe_[1]);
    thread_ = std::thread([this] { run(); });
    set_action(on_ignored_signal);
  } else {
    pipe_[0] = pipe_[1] = -1;
    set_action(SIG_IGN);
  }
}

IgnoredSignals::~IgnoredSignals() {
  set_action(SIG_IGN);
  g_report_fd.store(-1);
  if (thread_.joinable()) {
    // A blocking write of the stop byte: the pipe may be full of reports the thread has still to read.
    ::fcntl(pipe_[1], F_SETFL, 0);
    [[maybe_unused]] const ssize_t n = ::write(pipe_[1], &kStopByte, 1);
    thread_.join();
  }
  for (int& fd : pipe_) {
    if (fd >= 0) {
      ::close(fd);
      fd = -1;
    }
  }
}

const char* IgnoredSignals::name(int signal) {
  switch (signal) {
    case SIGHUP:
      return "SIGHUP";
    case SIGUSR1:
      return "SIGUSR1";
    case SIGUSR2:
      return "SIGUSR2";
    default:
      return "another signal";
  }
}

void IgnoredSignals::run() {
  for (;;) {
    unsigned char byte = 0;
    const ssize_t n = ::read(pipe_[0], &byte, 1);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n <= 0 || byte == kStopByte) {
      return;
    }
    report_(byte);
  }
}

}  // namespace robogame::process
