// The devices' share of a tick: RobotDevices::read + write against the rig's emulated drives (unix CAN
// socket) and cup switch (FIFO), the drives running and taking setpoints, the laser absent (its reopen
// runs on the helper, off the tick). The emulators are stepped outside the timed part; the clock is
// synthetic (20 ms a tick), so no sleeping. Only RobotDevices' public calls are used, so the same file
// measures an older RobotDevices too.
// Run: build/release/test/bench/devices/bench_devices (docs/service.md records the numbers).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "app/robogame-rig/emulators/cup/emulated_cup.hpp"
#include "app/robogame-rig/emulators/drives/emulated_drive_bus.hpp"
#include "app/robogame/robot_devices.hpp"
#include "firmware/motion/kinematics.hpp"

namespace robogame::app {
namespace {

constexpr core::Duration kTick = std::chrono::milliseconds(20);

double percentile(std::vector<double>& v, double q) {
  if (v.empty()) {
    return 0.0;
  }
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

void BM_RobotDevicesTick(benchmark::State& state) {
  const std::string base = "/tmp/robogame_bench_devices_" + std::to_string(::getpid());
  const std::string can_path = base + ".can";
  const std::string fifo_path = base + ".cup";
  std::string error;
  auto drives = rig::EmulatedDriveBus::listen(can_path, rig::EmulatedDriveBusParams{}, error);
  auto cup = rig::EmulatedCupSwitch::create_fifo(fifo_path, rig::EmulatedCupParams{}, error);
  if (!drives || !cup) {
    state.SkipWithError(error.c_str());
    return;
  }
  RobotDevicesParams params;
  params.can.interface = "unix:" + can_path;
  params.cup.source = "fifo:" + fifo_path;
  params.cup.active_low = false;
  params.laser.device = base + ".laser";  // absent
  params.model = motion::robotino3();
  RobotDevices devices(params);
  core::TimePoint now = core::time_from_ns(10'000'000'000);
  (void)devices.open(now);
  controller::Inputs in;
  controller::Outputs out;
  out.stop_reasons = controller::kStopNone;
  out.wheel_rpm = motion::wheels_from_twist(params.model, {0.2, 0.0, 0.1});
  auto step = [&] {
    drives->step(now);
    cup->step(now);
    now += kTick;
  };
  for (int i = 0; i < 500 && !in.drives.ok; ++i) {  // bring-up: at most 10 s of synthetic time
    devices.read(now, in);
    devices.write(now, out);
    step();
  }
  if (!in.drives.ok) {
    state.SkipWithError("the emulated drives did not come up");
    return;
  }
  std::vector<double> tick_us;
  tick_us.reserve(static_cast<std::size_t>(state.max_iterations));
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    devices.read(now, in);
    devices.write(now, out);
    const auto t1 = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(t1 - t0).count();
    state.SetIterationTime(seconds);
    tick_us.push_back(seconds * 1e6);
    step();
  }
  state.counters["median_us"] = percentile(tick_us, 0.5);
  state.counters["p99_us"] = percentile(tick_us, 0.99);
  state.counters["max_us"] = percentile(tick_us, 1.0);
  state.counters["drives_ok"] = in.drives.ok ? 1.0 : 0.0;
  state.counters["can_tx"] = static_cast<double>(devices.health().can_tx);
  std::remove(can_path.c_str());
  std::remove(fifo_path.c_str());
}
// 5000 ticks = 100 s of synthetic time.
BENCHMARK(BM_RobotDevicesTick)->UseManualTime()->Iterations(5000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace robogame::app

BENCHMARK_MAIN();
