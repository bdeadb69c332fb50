// robogame-tool ctl: talks to the running service over its local control socket.

#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/un.h>
#include <unistd.h>

#include <sys/time.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "app/robogame-tool/command.hpp"

namespace robogame::tool {
namespace {

constexpr const char* kDefaultSocket = "/run/robogame/control.sock";
constexpr std::chrono::milliseconds kReplyTimeout{3000};

int run_ctl(const std::string& socket_path, const std::vector<std::string>& words) {
  std::string request;
  for (const std::string& word : words) {
    if (!request.empty()) {
      request += ' ';
    }
    request += word;  // not `" " + std::string(...)`: GCC 12 at -O3 reports a false -Wrestrict there
  }
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (socket_path.size() >= sizeof addr.sun_path) {
    std::fprintf(stderr, "ctl: socket path too long: %s\n", socket_path.c_str());
    return 2;
  }
  std::memcpy(addr.sun_path, socket_path.c_str(), socket_path.size());
  // One deadline for the whole exchange: connecting (a full backlog waits), sending and the reply.
  const auto deadline = std::chrono::steady_clock::now() + kReplyTimeout;
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    std::fprintf(stderr, "ctl: socket: %s\n", std::strerror(errno));
    return 1;
  }
  // A Unix socket's connect waits for room in the listen backlog for at most the send timeout.
  const timeval connect_limit{kReplyTimeout.count() / 1000, (kReplyTimeout.count() % 1000) * 1000};
  setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &connect_limit, sizeof connect_limit);
  if (connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    std::fprintf(stderr, "ctl: cannot reach the service at %s: %s\n", socket_path.c_str(),
                 errno == EAGAIN ? "it accepts no connection (backlog full)" : std::strerror(errno));
    close(fd);
    return 1;
  }
  request += '\n';
  if (send(fd, request.data(), request.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(request.size())) {
    std::fprintf(stderr, "ctl: sending the request failed: %s\n", std::strerror(errno));
    close(fd);
    return 1;
  }
  std::string reply;
  char buf[512];
  bool complete = false;
  while (!complete) {
    const auto left =
        std::chrono::ceil<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    pollfd pfd{fd, POLLIN, 0};
    if (left.count() <= 0 || poll(&pfd, 1, static_cast<int>(left.count())) <= 0) {
      // Give up: shutting the connection down tells the service that this request is withdrawn (it runs no
      // request whose client has closed). A reply already sent is still read, so a request that did run
      // is reported as done, not as failed.
      shutdown(fd, SHUT_RDWR);
      ssize_t n = 0;
      while ((n = recv(fd, buf, sizeof buf, MSG_DONTWAIT)) > 0) {
        reply.append(buf, static_cast<std::size_t>(n));
      }
      if (reply.find('\n') != std::string::npos) {
        break;
      }
      std::fprintf(stderr, "ctl: no reply from the service within %lld ms; the request was withdrawn\n",
                   static_cast<long long>(kReplyTimeout.count()));
      close(fd);
      return 1;
    }
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n <= 0) {
      break;
    }
    reply.append(buf, static_cast<std::size_t>(n));
    complete = reply.find('\n') != std::string::npos;
  }
  close(fd);
  while (!reply.empty() && reply.back() == '\n') {
    reply.pop_back();
  }
  if (reply.rfind("error:", 0) == 0) {
    std::fprintf(stderr, "ctl: the service refused: %s\n", reply.c_str() + 7);
    return 1;
  }
  std::printf("%s\n", reply.c_str());
  return 0;
}

struct CtlOptions {
  std::string socket_path = kDefaultSocket;
  std::vector<std::string> request;
};

CommandRun setup_ctl(CLI::App& command) {
  auto o = std::make_shared<CtlOptions>();
  command.footer(
      std::string("requests:\n"
                  "  status         print the service's status (JSON)\n"
                  "  player ID      set the current player (0 = unknown)\n"
                  "  pause          pause the game (the robot stands still)\n"
                  "  resume         resume after pause or stop\n"
                  "  stop           stop the robot until resume\n"
                  "exit codes: 0 done, 1 the service refused or could not be reached, 2 usage error"));
  command
      .add_option("--socket", o->socket_path,
                  std::string("the control socket (default ") + kDefaultSocket + ")")
      ->option_text("PATH");
  command.add_option("REQUEST", o->request, "the request and its arguments (below)")
      ->required()
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  return [o] { return run_ctl(o->socket_path, o->request); };
}

const CommandRegistration kRegistration{{"ctl", "operator control of the running service", setup_ctl}};

}  // namespace
}  // namespace robogame::tool
