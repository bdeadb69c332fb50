// robogame-sim adapt: 4.2: skilled player on the unskilled base and the reverse.

#include "app/robogame-sim/experiments/experiments.hpp"
#include "app/robogame-sim/experiments/options.hpp"

namespace robogame::sim {
namespace {

const SimCommandRegistration kRegistration{
    {"adapt", "4.2: skilled player on the unskilled base and the reverse", run_adapt}};

}  // namespace
}  // namespace robogame::sim
