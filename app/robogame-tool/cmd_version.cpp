#include <cstdio>

#include "app/robogame-tool/command.hpp"

namespace robogame::tool {
namespace {

CommandRun setup_version(CLI::App& /*command*/) {
  return [] {
    std::printf("robogame-tool %s\n", ROBOGAME_VERSION);
    return 0;
  };
}

const CommandRegistration kRegistration{{"version", "print the version (as --version)", setup_version}};

}  // namespace
}  // namespace robogame::tool
