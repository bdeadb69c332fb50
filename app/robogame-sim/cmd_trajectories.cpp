// robogame-sim trajectories: 4.3: one game against each trained base.

#include "app/robogame-sim/experiments/experiments.hpp"
#include "app/robogame-sim/experiments/options.hpp"

namespace robogame::sim {
namespace {

const SimCommandRegistration kRegistration{
    {"trajectories", "4.3: one game against each trained base", run_trajectories}};

}  // namespace
}  // namespace robogame::sim
