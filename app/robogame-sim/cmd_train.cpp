// robogame-sim train: 4.1: trains an empty case base (--player unskilled|skilled).

#include "app/robogame-sim/experiments/experiments.hpp"
#include "app/robogame-sim/experiments/options.hpp"

namespace robogame::sim {
namespace {

const SimCommandRegistration kRegistration{
    {"train", "4.1: trains an empty case base (--player unskilled|skilled)", run_train}};

}  // namespace
}  // namespace robogame::sim
