// robogame-rig: the simulated world behind emulated devices, for running the unchanged robogame service
// against it (docs/rig.md).
//
// Exit codes: 0 clean stop (SIGINT/SIGTERM or the `quit` command); 1 a device or file could not be created;
// 2 a usage or configuration error.

#include <cstdio>
#include <string>

#include "app/cli/cli.hpp"
#include "app/process/stop_signals.hpp"
#include "app/robogame-rig/rig/rig.hpp"

namespace {

using robogame::process::kExitOk;
using robogame::process::kExitRuntime;
using robogame::process::kExitUsage;

std::string description() {
  return std::string(
             "Runs the simulated room, person and ball (as robogame-sim) in real time behind emulated\n"
             "devices: CiA 402 drives on DIR/can0.sock, a URG-04LX on a pty linked at DIR/laser, the cup\n"
             "switch on DIR/cup.fifo. Writes the service's configuration for them and then DIR/ready.\n"
             "Start the service with LD_PRELOAD set to the pty shim (docs/rig.md).\n\n") +
         robogame::rig::rig_command_usage() +
         "\nexit codes: 0 clean stop, 1 device or file failure, 2 usage or configuration error";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace robogame;
  std::string config_path;
  CLI::App app(description(), "robogame-rig");
  cli::configure(app);
  app.add_option("--config", config_path, "the rig's configuration (TOML; see config/rig.toml)")
      ->option_text("FILE")
      ->required();
  if (auto code = cli::parse(app, argc, argv)) {
    return *code;
  }
  const rig::RigConfigResult loaded = rig::load_rig_config(config_path);
  for (const config::ConfigError& e : loaded.errors) {
    std::fprintf(stderr, "%s\n", config::format_error(config_path, e).c_str());
  }
  if (!loaded.ok()) {
    std::fprintf(stderr, "robogame-rig: %zu configuration error(s); not starting\n", loaded.errors.size());
    return kExitUsage;
  }

  const std::atomic<bool>& stop = process::install_stop_signals();
  rig::Rig rig(loaded.params);
  std::string error;
  if (!rig.start(error)) {
    std::fprintf(stderr, "robogame-rig: %s\n", error.c_str());
    return kExitRuntime;
  }
  rig.run(stop);
  if (!rig.finish(error)) {
    std::fprintf(stderr, "robogame-rig: latency log: %s\n", error.c_str());
    return kExitRuntime;
  }
  return kExitOk;
}
