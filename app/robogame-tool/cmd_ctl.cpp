// robogame-tool ctl: talks to the running service over its local control socket.

#include <cstdio>
#include <string>

#include "app/robogame-tool/command.hpp"
#include "app/robogame-tool/control_client.hpp"

namespace robogame::tool {
namespace {

constexpr const char* kDefaultSocket = kDefaultControlSocket;

void usage(std::FILE* out) {
  std::fprintf(out,
               "usage: robogame-tool ctl [--socket PATH] REQUEST\n"
               "  status         print the service's status (JSON)\n"
               "  player ID      set the current player (0 = unknown)\n"
               "  pause          pause the game (the robot stands still)\n"
               "  resume         resume after pause or stop\n"
               "  stop           stop the robot until resume\n"
               "  db-copy NAME   write a copy of the live database to NAME beside the socket\n"
               "default socket: %s\n"
               "exit codes: 0 done, 1 the service refused or could not be reached, 2 usage error\n",
               kDefaultSocket);
}

int run_ctl(std::span<const std::string_view> args) {
  std::string socket_path = kDefaultSocket;
  std::string request;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--help" || args[i] == "-h") {
      usage(stdout);
      return 0;
    }
    if (args[i] == "--socket") {
      if (i + 1 >= args.size()) {
        std::fprintf(stderr, "ctl: --socket needs a path\n");
        return 2;
      }
      socket_path = std::string(args[++i]);
      continue;
    }
    if (!request.empty()) {
      request += ' ';
    }
    request += args[i];  // not `" " + std::string(...)`: GCC 12 at -O3 reports a false -Wrestrict there
  }
  if (request.empty()) {
    usage(stderr);
    return 2;
  }
  std::string reply;
  std::string error;
  if (!control_request(socket_path, request, reply, error)) {
    std::fprintf(stderr, "ctl: %s\n", error.c_str());
    return error.rfind("socket path too long", 0) == 0 ? 2 : 1;
  }
  if (reply.rfind("error:", 0) == 0) {
    std::fprintf(stderr, "ctl: the service refused: %s\n", reply.c_str() + 7);
    return 1;
  }
  std::printf("%s\n", reply.c_str());
  return 0;
}

const CommandRegistration kRegistration{{"ctl", "operator control of the running service", run_ctl}};

}  // namespace
}  // namespace robogame::tool
