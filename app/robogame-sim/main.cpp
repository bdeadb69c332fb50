// robogame-sim: the simulated world running the real controller, and the paper's experiments. Each
// subcommand is one cmd_*.cpp beside this file (SimCommandRegistration, experiments/options.hpp).

#include <cstdio>
#include <string>
#include <vector>

#include "app/robogame-sim/experiments/options.hpp"

int main(int argc, char** argv) {
  using namespace robogame::sim;
  const std::vector<std::string> args(argv + 1, argv + argc);
  std::string error;
  int exit_code = 0;
  auto opts = parse_options(args, error, exit_code);
  if (!opts) {
    if (!error.empty()) {
      std::fprintf(stderr, "%s\n", error.c_str());
    }
    return exit_code;
  }
  std::vector<std::string> config_errors;
  if (!apply_config_file(*opts, config_errors)) {
    for (const std::string& e : config_errors) {
      std::fprintf(stderr, "robogame-sim: %s\n", e.c_str());
    }
    return 2;
  }
  for (const SimCommand& c : sim_commands()) {
    if (c.name == opts->command) {
      return c.run(*opts);
    }
  }
  return 2;  // not reached: the parser accepts registered commands only
}
