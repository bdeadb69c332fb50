#pragma once
// The subcommands of robogame-sim. Each writes its data files (CSV/JSON) into opts.out, then draws its
// figures (PNG and SVG) with a script under scripts/, and prints the seed, progress and the speed factor.
// Each returns the process exit code: 0 done, 1 failed (message on stderr), 2 usage.

#include "app/robogame-sim/experiments/options.hpp"

namespace robogame::sim {

int run_play(const Options& opts);
int run_train(const Options& opts);
int run_adapt(const Options& opts);
int run_trajectories(const Options& opts);
int run_learning_rate(const Options& opts);
int run_field(const Options& opts);

}  // namespace robogame::sim
