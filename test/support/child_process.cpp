#include "test/support/child_process.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>

namespace robogame::testing {

using Clock = std::chrono::steady_clock;

ChildProcess::ChildProcess(const std::vector<std::string>& args) {
  int out[2];
  if (args.empty() || ::pipe(out) != 0) {
    return;
  }
  // argv is built before the fork: the child of a threaded test may only call async-signal-safe functions.
  std::vector<char*> argv;
  for (const std::string& a : args) {
    argv.push_back(const_cast<char*>(a.c_str()));
  }
  argv.push_back(nullptr);
  pid_ = ::fork();
  if (pid_ == 0) {
    ::dup2(out[1], STDOUT_FILENO);
    ::dup2(out[1], STDERR_FILENO);
    ::close(out[0]);
    ::close(out[1]);
    ::unsetenv("JOURNAL_STREAM");
    ::unsetenv("NOTIFY_SOCKET");
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(out[1]);
  if (pid_ < 0) {
    ::close(out[0]);
    return;
  }
  out_ = out[0];
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !reaped_) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  if (out_ >= 0) {
    ::close(out_);
  }
}

bool ChildProcess::read_some(int timeout_ms) {
  if (out_ < 0) {
    return false;
  }
  pollfd p{out_, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) <= 0) {
    return true;
  }
  char buf[4096];
  const ssize_t n = ::read(out_, buf, sizeof buf);
  if (n <= 0) {
    return false;
  }
  log_.append(buf, static_cast<std::size_t>(n));
  return true;
}

bool ChildProcess::wait_for_text(const std::string& text, std::chrono::milliseconds limit) {
  const auto give_up = Clock::now() + limit;
  while (log_.find(text) == std::string::npos && Clock::now() < give_up && read_some(100)) {
  }
  return log_.find(text) != std::string::npos;
}

bool ChildProcess::running() {
  if (pid_ <= 0 || reaped_) {
    return false;
  }
  int status = 0;
  if (::waitpid(pid_, &status, WNOHANG) == 0) {
    return true;
  }
  reaped_ = true;
  status_ = status;
  return false;
}

int ChildProcess::wait_exit(std::chrono::milliseconds limit) {
  if (pid_ <= 0) {
    return -1;
  }
  const auto give_up = Clock::now() + limit;
  while (running() && Clock::now() < give_up) {
    read_some(50);
  }
  if (running()) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, &status_, 0);
    reaped_ = true;
    return -1;
  }
  while (read_some(50)) {
  }
  return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
}

ChildOutcome run_child(const std::vector<std::string>& args, std::chrono::milliseconds limit) {
  ChildProcess child(args);
  const int code = child.wait_exit(limit);
  return {code, child.log()};
}

}  // namespace robogame::testing
