// robogame-sim: the simulated world running the real controller, and the paper's experiments.

#include <cstdio>
#include <string>
#include <vector>

#include "app/robogame-sim/experiments/experiments.hpp"
#include "app/robogame-sim/experiments/options.hpp"
#include "app/robogame-sim/recorder/recording.hpp"
#include "app/robogame-sim/safety/safety_sweep.hpp"

int main(int argc, char** argv) {
  using namespace robogame::sim;
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && (args[0] == "-h" || args[0] == "--help" || args[0] == "help")) {
    std::fputs(usage().c_str(), stdout);
    return 0;
  }
  std::string error;
  auto opts = parse_options(args, error);
  if (!opts) {
    std::fprintf(stderr, "robogame-sim: %s\n%s", error.c_str(), usage().c_str());
    return 2;
  }
  std::vector<std::string> config_errors;
  if (!apply_config_file(*opts, config_errors)) {
    for (const std::string& e : config_errors) {
      std::fprintf(stderr, "robogame-sim: %s\n", e.c_str());
    }
    return 2;
  }
  const std::string& c = opts->command;
  if (c == "play")
    return run_play(*opts);
  if (c == "train")
    return run_train(*opts);
  if (c == "adapt")
    return run_adapt(*opts);
  if (c == "trajectories")
    return run_trajectories(*opts);
  if (c == "learning-rate")
    return run_learning_rate(*opts);
  if (c == "field")
    return run_field(*opts);
  if (c == "record")
    return run_record(opts->out, opts->scenario, opts->seed, opts->duration_s);
  if (c == "all")
    return run_all(*opts);
  if (c == "safety")
    return run_safety(*opts);
  std::fprintf(stderr, "robogame-sim: unknown command '%s'\n%s", c.c_str(), usage().c_str());
  return 2;
}
