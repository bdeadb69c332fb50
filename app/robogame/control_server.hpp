#pragma once
// The operator's local control socket (AF_UNIX stream, no network port), served by its own thread so that
// the loop never waits on a client. See control_protocol.hpp for the requests.

#include <string>
#include <thread>

#include "app/robogame/operator_state.hpp"

namespace robogame::app {

struct ControlServerParams {
  std::string socket_path = "/run/robogame/control.sock";
  std::string group;     // group that may connect (chown); empty = the service's own group
  unsigned mode = 0660;  // permission bits of the socket file
};

class ControlServer {
 public:
  explicit ControlServer(OperatorState& state) : state_(state) {}
  ControlServer(const ControlServer&) = delete;
  ControlServer& operator=(const ControlServer&) = delete;
  ~ControlServer() { stop(); }

  // Binds the socket (replacing a stale socket file left by a previous run), applies mode and group, and
  // starts the serving thread. Returns false with `error` set naming the path and the reason.
  bool start(const ControlServerParams& params, std::string& error);
  // Stops the thread and removes the socket file. Safe to call twice.
  void stop();

  unsigned long requests_served() const { return served_; }

 private:
  void serve();
  void handle_client(int client);

  OperatorState& state_;
  std::string path_;
  int listen_fd_ = -1;
  int wake_pipe_[2] = {-1, -1};
  std::thread thread_;
  unsigned long served_ = 0;
};

}  // namespace robogame::app
