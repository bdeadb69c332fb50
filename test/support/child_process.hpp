// A program run as a child process by the tests that start the service or its tools (fork + execv): its
// stdout and stderr go into one pipe that the test reads, and a child still running when the object goes
// is killed. The time limits only turn a hang into a failure.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace robogame::testing {

class ChildProcess {
 public:
  // Starts args[0] (a path) with `args`, outside systemd (JOURNAL_STREAM and NOTIFY_SOCKET unset). When
  // the fork fails, pid() is -1 and the child reads as exited with -1.
  explicit ChildProcess(const std::vector<std::string>& args);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  // Everything read from the child's output so far.
  const std::string& log() const { return log_; }

  // Reads what the child wrote within `timeout_ms` into log(). False at the end of its output.
  bool read_some(int timeout_ms);
  // Reads until `text` is in the output, or the limit passes or the output ends. Returns whether it is.
  bool wait_for_text(const std::string& text, std::chrono::milliseconds limit);
  // Whether the child has not exited yet (reaps it when it has).
  bool running();
  // Waits for the exit, reading the output meanwhile and to its end. Returns the exit code, or -1 when it
  // was killed by a signal or outlived `limit` (then it is killed).
  int wait_exit(std::chrono::milliseconds limit);

 private:
  pid_t pid_ = -1;
  int out_ = -1;
  bool reaped_ = false;
  int status_ = 0;
  std::string log_;
};

struct ChildOutcome {
  int code;  // as ChildProcess::wait_exit
  std::string log;
};

// Runs `args` to its end (killed after `limit`). Returns the exit code and the output.
ChildOutcome run_child(const std::vector<std::string>& args,
                       std::chrono::milliseconds limit = std::chrono::seconds(20));

}  // namespace robogame::testing
