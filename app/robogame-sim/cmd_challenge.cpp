// robogame-sim challenge: success per evaluation period with PSI held fixed, for players of skill 0.1..0.9.

#include "app/robogame-sim/experiments/experiments.hpp"
#include "app/robogame-sim/experiments/options.hpp"

namespace robogame::sim {
namespace {

const SimCommandRegistration kRegistration{
    {"challenge", "success per period with PSI held at 0..1 for players of skill 0.1..0.9 (challenge.csv)",
     run_challenge}};

}  // namespace
}  // namespace robogame::sim
