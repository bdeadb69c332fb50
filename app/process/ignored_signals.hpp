#pragma once
// SIGHUP, SIGUSR1 and SIGUSR2 end a process by default, at once: no log line, no orderly stop of the
// drives, no commit of the game under way, the control socket left behind. The service ignores them and
// logs each one instead (docs/service.md). SIGHUP does not reload the configuration.

#include <functional>
#include <thread>

namespace robogame::process {

class IgnoredSignals {
 public:
  // Installs the handlers and starts the reporting thread, which calls `report(signal)` once for each of
  // the three signals received (from that thread, never from the handler). Construct once, after the
  // logger is up. If the pipe cannot be made the signals are still ignored, only not reported. Never fails.
  explicit IgnoredSignals(std::function<void(int signal)> report);
  // Stops the thread; the signals stay ignored (SIG_IGN) from here to the exit.
  ~IgnoredSignals();
  IgnoredSignals(const IgnoredSignals&) = delete;
  IgnoredSignals& operator=(const IgnoredSignals&) = delete;

  // "SIGHUP", "SIGUSR1", "SIGUSR2", else "another signal" (for the log line).
  static const char* name(int signal);

 private:
  void run();

  std::function<void(int)> report_;
  int pipe_[2] = {-1, -1};
  std::thread thread_;
};

}  // namespace robogame::process
