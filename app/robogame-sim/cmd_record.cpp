// robogame-sim record: a labelled laser recording for scoring the person tracker (docs/perception.md).

#include "app/robogame-sim/experiments/options.hpp"
#include "app/robogame-sim/recorder/recording.hpp"

namespace robogame::sim {
namespace {

int run_record_command(const Options& opts) {
  return run_record(opts.out, opts.scenario, opts.seed, opts.duration_s);
}

const SimCommandRegistration kRegistration{
    {"record", "a labelled laser recording (scans.csv, gt.csv, odometry.csv) into --out",
     run_record_command}};

}  // namespace
}  // namespace robogame::sim
