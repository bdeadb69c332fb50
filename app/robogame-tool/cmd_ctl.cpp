// robogame-tool ctl: talks to the running service over its local control socket.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/robogame-tool/command.hpp"
#include "app/robogame-tool/control_client.hpp"

namespace robogame::tool {
namespace {

constexpr const char* kDefaultSocket = kDefaultControlSocket;

int run_ctl(const std::string& socket_path, const std::vector<std::string>& words) {
  std::string request;
  for (const std::string& word : words) {
    if (!request.empty()) {
      request += ' ';
    }
    request += word;  // not `" " + std::string(...)`: GCC 12 at -O3 reports a false -Wrestrict there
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
                  "  db-copy NAME   write a copy of the live database to NAME beside the socket\n"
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
