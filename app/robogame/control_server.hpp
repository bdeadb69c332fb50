#pragma once
// The operator's local control socket (AF_UNIX stream, no network port), served by its own thread so that
// the loop never waits on a client. See control_protocol.hpp for the requests.

#include <sys/types.h>

#include <string>
#include <thread>

#include "app/robogame/operator_state.hpp"

namespace robogame::app {

struct ControlServerParams {
  std::string socket_path = "/run/robogame/control.sock";
  std::string group;     // group that may connect (chown); empty = the service's own group
  unsigned mode = 0660;  // permission bits of the socket file
};

// How start() ended.
enum class ControlStart {
  kListening,  // bound, serving
  kInUse,      // another process answers on the socket: a second instance of the service
  kFailed,     // anything else (bad path, not a socket there, bind, group, mode); `error` says what
};

class ControlServer {
 public:
  explicit ControlServer(OperatorState& state) : state_(state) {}
  ControlServer(const ControlServer&) = delete;
  ControlServer& operator=(const ControlServer&) = delete;
  ~ControlServer() { stop(); }

  // Binds the socket, applies mode and group, and starts the serving thread. What is at the path already:
  // a socket nobody answers on (left by a killed run) is removed first; a socket that answers is another
  // instance (kInUse, nothing touched); anything that is not a socket (the database, the configuration, a
  // directory) is never removed (kFailed). Returns kListening, or the failure with `error` set naming the
  // path and the reason.
  ControlStart start(const ControlServerParams& params, std::string& error);
  // Stops the thread and removes the socket file, only if it is still the one start() bound (same device
  // and inode): a socket another process put there since is left alone. Safe to call twice.
  void stop();

  unsigned long requests_served() const { return served_; }

 private:
  void serve();
  void handle_client(int client);

  OperatorState& state_;
  std::string path_;  // the socket file start() bound, "" when none
  dev_t bound_dev_ = 0;
  ino_t bound_ino_ = 0;
  int listen_fd_ = -1;
  int wake_pipe_[2] = {-1, -1};
  std::thread thread_;
  unsigned long served_ = 0;
};

}  // namespace robogame::app
