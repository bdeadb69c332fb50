// robogame-sim field: figures 3 and 4: the potential field at --psi X.

#include "app/robogame-sim/experiments/experiments.hpp"
#include "app/robogame-sim/experiments/options.hpp"

namespace robogame::sim {
namespace {

const SimCommandRegistration kRegistration{
    {"field", "figures 3 and 4: the potential field at --psi X", run_field}};

}  // namespace
}  // namespace robogame::sim
