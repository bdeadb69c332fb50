// robogame-sim play: one player plays a session (default: improving player, 10 games), live status.

#include "app/robogame-sim/experiments/experiments.hpp"
#include "app/robogame-sim/experiments/options.hpp"

namespace robogame::sim {
namespace {

const SimCommandRegistration kRegistration{
    {"play", "one player plays a session (default: improving player, 10 games), live status", run_play}};

}  // namespace
}  // namespace robogame::sim
