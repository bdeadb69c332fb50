#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "app/logging/logging.hpp"
#include "app/robogame/builtin_world.hpp"
#include "app/robogame/service_loop.hpp"
#include "hal/clock/monotonic_clock.hpp"
#include "test/support/alloc_counter.hpp"

namespace robogame::app {
namespace {

// Records what the loop wrote, so a test can see the last command.
class RecordingWorld final : public Devices {
 public:
  void read(core::TimePoint now, controller::Inputs& in) override { inner.read(now, in); }
  void write(core::TimePoint now, const controller::Outputs& out) override {
    ++writes;
    last = out;
    inner.write(now, out);
  }
  BuiltinWorld inner;
  int writes = 0;
  controller::Outputs last;
};

TEST(ServiceLoop, TicksAllocateNothingAfterStartUp) {
  // The production logger (async, preallocated queue): health lines must not allocate either.
  std::string error;
  ASSERT_TRUE(logging::setup_logging("info", logging::Destination::kTerminal, error)) << error;
  RecordingWorld world;
  // A short health interval so that health lines are part of the measured ticks.
  ServiceLoop loop({50.0, 0.5}, controller::ControllerParams{}, world);
  const core::TimePoint start = hal::monotonic_now();
  loop.tick(start, start, 0);  // first tick: start-up work allowed
  test::AllocationScope scope;
  for (int i = 1; i <= 500; ++i) {
    const core::TimePoint t = start + loop.period() * i;
    loop.tick(t, t, 0);
  }
  EXPECT_EQ(scope.allocations(), 0U);
  EXPECT_EQ(loop.stats().ticks(), 501U);
  EXPECT_EQ(world.writes, 501);
  logging::shutdown_logging();
}

TEST(ServiceLoop, MissedDeadlineStopsTheNextTick) {
  RecordingWorld world;
  // A 1 s period so that the ticks' own work never counts as an overrun on a loaded machine.
  ServiceLoop loop({1.0, 10.0}, controller::ControllerParams{}, world);
  const core::TimePoint t0 = hal::monotonic_now();
  loop.tick(t0, t0, 0);
  EXPECT_EQ(world.last.stop_reasons & controller::kStopLoopOverrun, 0U);
  const core::TimePoint t1 = t0 + loop.period() * 3;
  loop.tick(t1, t1, 2);  // two deadlines were missed before this tick
  const core::TimePoint t2 = t1 + loop.period();
  loop.tick(t2, t2, 0);
  EXPECT_NE(world.last.stop_reasons & controller::kStopLoopOverrun, 0U);
  EXPECT_EQ(loop.stats().overruns(), 1U);
}

TEST(ServiceLoop, RunStopsOnFlagAndLeavesZeroCommand) {
  RecordingWorld world;
  ServiceLoop loop({200.0, 10.0}, controller::ControllerParams{}, world);
  std::atomic<bool> stop{false};
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    stop.store(true);
  });
  std::string error;
  const int code = loop.run(stop, std::nullopt, error);
  stopper.join();
  EXPECT_EQ(code, 0) << error;
  EXPECT_GT(loop.stats().ticks(), 0U);
  EXPECT_EQ(world.last.command, core::Twist2{});
  EXPECT_NE(world.last.stop_reasons, 0U);
}

TEST(ServiceLoop, RunHonoursDuration) {
  RecordingWorld world;
  ServiceLoop loop({100.0, 10.0}, controller::ControllerParams{}, world);
  std::atomic<bool> stop{false};
  std::string error;
  const core::TimePoint start = hal::monotonic_now();
  EXPECT_EQ(loop.run(stop, core::from_seconds(0.2), error), 0);
  const double elapsed = core::to_seconds(hal::monotonic_now() - start);
  EXPECT_GE(elapsed, 0.2);
  // Every deadline in 0.2 s is either ticked or counted as missed (a loaded machine misses some).
  EXPECT_GE(loop.stats().ticks() + loop.stats().missed_deadlines(), 20U);
}

}  // namespace
}  // namespace robogame::app
