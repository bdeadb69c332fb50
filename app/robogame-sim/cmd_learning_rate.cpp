// robogame-sim learning-rate: 4.4: 50 scripted games for L = 0, 20, ..., 100.

#include "app/robogame-sim/experiments/experiments.hpp"
#include "app/robogame-sim/experiments/options.hpp"

namespace robogame::sim {
namespace {

const SimCommandRegistration kRegistration{
    {"learning-rate", "4.4: 50 scripted games for L = 0, 20, ..., 100", run_learning_rate}};

}  // namespace
}  // namespace robogame::sim
