#include <cstdio>

#include "app/robogame-tool/command.hpp"

namespace robogame::tool {
namespace {

int run_version(std::span<const std::string_view> /*args*/) {
  std::printf("robogame-tool %s\n", ROBOGAME_VERSION);
  return 0;
}

const CommandRegistration kRegistration{{"version", "print the version", run_version}};

}  // namespace
}  // namespace robogame::tool
