#pragma once
// The operator's local control socket (AF_UNIX stream, no network port), served by its own thread so that
// the loop never waits on a client. See control_protocol.hpp for the requests.
//
// Up to kMaxClients connections are served at once (one thread, non-blocking sockets, poll); further ones
// wait in the listen backlog. Each request has one deadline, kRequestTimeout after it was accepted, however
// the bytes trickle in. A request whose client has closed its connection before the request is applied is
// dropped, not executed: a client that gave up (ctl's deadline) does not have its command run later.
// docs/service.md "Operator control" states the contract.

#include <sys/types.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <string>
#include <string_view>
#include <thread>
#include <utility>

#include "app/robogame/control_protocol.hpp"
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
  static constexpr std::size_t kMaxClients = 8;                      // connections served at once
  static constexpr int kListenBacklog = 16;                          // connections waiting beyond those
  static constexpr std::chrono::milliseconds kRequestTimeout{1000};  // accept to complete request line

  explicit ControlServer(OperatorState& state) : state_(state) {}
  ControlServer(const ControlServer&) = delete;
  ControlServer& operator=(const ControlServer&) = delete;
  ~ControlServer() { stop(); }

  // Where db-copy requests go (before start()); without one they are refused.
  void set_database_copier(DatabaseCopier copier) { copy_database_ = std::move(copier); }

  // Binds the socket, applies mode and group, and starts the serving thread. What is at the path already:
  // a socket nobody answers on (left by a killed run) is removed first; a socket that answers is another
  // instance (kInUse, nothing touched); anything that is not a socket (the database, the configuration, a
  // directory) is never removed (kFailed). Returns kListening, or the failure with `error` set naming the
  // path and the reason.
  ControlStart start(const ControlServerParams& params, std::string& error);
  // Stops the thread and removes the socket file, only if it is still the one start() bound (same device
  // and inode): a socket another process put there since is left alone. Safe to call twice.
  void stop();

  // Requests answered (applied or refused).
  unsigned long requests_served() const { return served_.load(std::memory_order_relaxed); }
  // Complete requests dropped unexecuted because their client had already closed the connection.
  unsigned long requests_abandoned() const { return abandoned_.load(std::memory_order_relaxed); }
  // Requests applied whose reply could not be delivered (the client went away in between).
  unsigned long replies_lost() const { return replies_lost_.load(std::memory_order_relaxed); }

 private:
  struct Client {
    int fd = -1;
    std::chrono::steady_clock::time_point deadline{};
    std::size_t used = 0;
    std::array<char, kMaxControlRequest + 1> buf{};  // the byte past the limit shows a line is too long
  };

  void serve();
  void accept_clients(std::chrono::steady_clock::time_point now);
  // Reads what is there; answers and closes the client once its request is complete or refused.
  void read_client(Client& client);
  // Runs a complete request unless its client has gone, and answers.
  void apply(Client& client, std::string_view request);
  void finish(Client& client, const std::string& reply);
  void drop(Client& client);

  OperatorState& state_;
  DatabaseCopier copy_database_;
  std::string path_;  // the socket file start() bound, "" when none
  dev_t bound_dev_ = 0;
  ino_t bound_ino_ = 0;
  int listen_fd_ = -1;
  int wake_pipe_[2] = {-1, -1};
  std::thread thread_;
  std::array<Client, kMaxClients> clients_{};
  std::atomic<unsigned long> served_{0};
  std::atomic<unsigned long> abandoned_{0};
  std::atomic<unsigned long> replies_lost_{0};
};

}  // namespace robogame::app
