// robogame-tool ctl: talks to the running service over its local control socket.

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "app/robogame-tool/command.hpp"

namespace robogame::tool {
namespace {

constexpr const char* kDefaultSocket = "/run/robogame/control.sock";
constexpr int kReplyTimeoutMs = 3000;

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
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0 || connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    std::fprintf(stderr, "ctl: cannot reach the service at %s: %s\n", socket_path.c_str(),
                 std::strerror(errno));
    if (fd >= 0) {
      close(fd);
    }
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
  for (;;) {
    pollfd pfd{fd, POLLIN, 0};
    if (poll(&pfd, 1, kReplyTimeoutMs) <= 0) {
      std::fprintf(stderr, "ctl: no reply from the service within %d ms\n", kReplyTimeoutMs);
      close(fd);
      return 1;
    }
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n <= 0) {
      break;
    }
    reply.append(buf, static_cast<std::size_t>(n));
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
