// robogame-sim safety: the safety sweep across scenes, players and bystanders (docs/simulator.md).

#include "app/robogame-sim/experiments/options.hpp"
#include "app/robogame-sim/safety/safety_sweep.hpp"

namespace robogame::sim {
namespace {

const SimCommandRegistration kRegistration{
    {"safety", "the safety sweep: --games N across scenes, players and bystanders (default 100)",
     run_safety}};

}  // namespace
}  // namespace robogame::sim
