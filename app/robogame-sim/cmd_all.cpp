// robogame-sim all: every experiment above into one folder.

#include "app/robogame-sim/experiments/experiments.hpp"
#include "app/robogame-sim/experiments/options.hpp"

namespace robogame::sim {
namespace {

const SimCommandRegistration kRegistration{
    {"all", "every experiment (train, adapt, trajectories, learning-rate, field) into one folder", run_all}};

}  // namespace
}  // namespace robogame::sim
