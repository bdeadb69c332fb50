// The cup switch through libgpiod's own event decoder, fed by the emulated switch over a pipe (facts.md
// section 8: gpiod_line_event_read_fd decodes struct gpioevent_data from any fd).
#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

#include "app/robogame-rig/emulators/cup/emulated_cup.hpp"
#include "hal/gpio/cup_switch.hpp"
#include "test/support/alloc_counter.hpp"

namespace robogame::hal::gpio {
namespace {

using std::chrono::milliseconds;

core::TimePoint at_ms(std::int64_t ms) {
  return core::time_from_ns(1'000'000'000 + ms * 1'000'000);
}

struct CupRig {
  CupRig(CupSwitchParams params = {}, rig::EmulatedCupParams emu_params = {}) {
    int fds[2];
    EXPECT_EQ(::pipe(fds), 0);
    emulator = std::make_unique<rig::EmulatedCupSwitch>(fds[1], emu_params);
    sw = CupSwitch::from_event_fd(at_ms(0), fds[0], params, error);
  }
  // Steps both in 1 ms steps up to `until_ms`; returns the first time the level was `level`, or -1.
  std::int64_t run(std::int64_t from_ms, std::int64_t until_ms, bool level) {
    std::int64_t first = -1;
    for (std::int64_t t = from_ms; t <= until_ms; ++t) {
      emulator->step(at_ms(t));
      if (t % 5 == 0) {  // the loop polls every 5 ms here
        sw->poll(at_ms(t));
        if (first < 0 && sw->ball_in_cup() == level) {
          first = t;
        }
      }
    }
    return first;
  }
  std::string error;
  std::unique_ptr<rig::EmulatedCupSwitch> emulator;
  std::unique_ptr<CupSwitch> sw;
};

// The level is reported as read at each poll, with no settle time of the hal's own (the game's
// cup_settle_s is the one threshold): a bouncy hand-over shows within the bounce (at most 6 ms) and one
// 5 ms poll, not after a 20 ms debounce as before.
TEST(CupSwitch, AHandOverIsSeenAtTheNextPollAndHoldsAfterTheBounce) {
  CupRig rig;
  ASSERT_TRUE(rig.sw) << rig.error;
  EXPECT_FALSE(rig.sw->ball_in_cup());
  rig.emulator->set_ball_in_cup(at_ms(100), true);
  const std::int64_t seen = rig.run(0, 200, true);
  EXPECT_GE(seen, 100);
  EXPECT_LE(seen, 110);  // within the bounce and one poll
  EXPECT_TRUE(rig.sw->ball_in_cup());
  EXPECT_EQ(rig.emulator->edges_written(), 7U);  // 3 reversals: the bounce really was on the wire
  EXPECT_EQ(rig.sw->counters().events, 7U);
  rig.emulator->set_ball_in_cup(at_ms(300), false);
  const std::int64_t released = rig.run(201, 400, false);
  EXPECT_GE(released, 300);
  EXPECT_LE(released, 310);
  EXPECT_FALSE(rig.sw->ball_in_cup());
  EXPECT_TRUE(rig.sw->status(at_ms(400)).ok);
}

TEST(CupSwitch, EveryPollAfterTheBounceShowsTheHandOversLevel) {
  CupRig rig;
  ASSERT_TRUE(rig.sw) << rig.error;
  bool set = false;
  for (std::int64_t t = 0; t < 3000; ++t) {
    if (t % 500 == 100) {
      set = (t / 500) % 2 == 0;
      rig.emulator->set_ball_in_cup(at_ms(t), set);
    }
    rig.emulator->step(at_ms(t));
    if (t % 5 == 0) {
      rig.sw->poll(at_ms(t));
      if (t % 500 >= 110 || (t >= 600 && t % 500 < 100)) {
        ASSERT_EQ(rig.sw->ball_in_cup(), set) << "at " << t << " ms";
      }
    }
  }
  EXPECT_GE(rig.sw->counters().events, 6U * 7U);
}

TEST(CupSwitch, FlappingSwitchIsReportedNotOk) {
  CupRig rig;
  ASSERT_TRUE(rig.sw) << rig.error;
  rig.emulator->start_flapping(at_ms(0), milliseconds(40));  // a loose contact: 25 edges a second
  rig.run(0, 1000, true);
  EXPECT_TRUE(rig.sw->flapping());
  EXPECT_FALSE(rig.sw->status(at_ms(1000)).ok);
  rig.emulator->stop_flapping();
  rig.run(1001, 2500, false);
  EXPECT_FALSE(rig.sw->flapping());
  EXPECT_TRUE(rig.sw->status(at_ms(2500)).ok);
}

TEST(CupSwitch, StuckSwitchIsReportedNotOk) {
  CupSwitchParams params;
  params.monitor.stuck_active_after = std::chrono::seconds(2);
  CupRig rig(params);
  ASSERT_TRUE(rig.sw) << rig.error;
  rig.emulator->set_ball_in_cup(at_ms(10), true);
  rig.run(0, 100, true);
  rig.emulator->set_stuck(true);
  rig.emulator->set_ball_in_cup(at_ms(200), false);  // taken out, but the contact stays closed
  rig.run(101, 2200, false);
  EXPECT_TRUE(rig.sw->ball_in_cup());
  EXPECT_TRUE(rig.sw->stuck(at_ms(2200)));
  EXPECT_FALSE(rig.sw->status(at_ms(2200)).ok);
}

TEST(CupSwitch, PollDoesNotAllocate) {
  CupRig rig;
  ASSERT_TRUE(rig.sw) << rig.error;
  rig.emulator->set_ball_in_cup(at_ms(10), true);
  rig.emulator->step(at_ms(50));
  test::AllocationScope scope;
  for (std::int64_t t = 50; t < 200; t += 5) {
    rig.sw->poll(at_ms(t));
  }
  EXPECT_EQ(scope.allocations(), 0U);
  EXPECT_TRUE(rig.sw->ball_in_cup());
}

TEST(CupSwitch, TheRigFifoWorksByPath) {
  const std::string path = ::testing::TempDir() + "robogame_cup_" + std::to_string(::getpid()) + ".fifo";
  std::string error;
  auto emulator = rig::EmulatedCupSwitch::create_fifo(path, rig::EmulatedCupParams{}, error);
  ASSERT_TRUE(emulator) << error;
  CupSwitchParams params;
  params.source = "fifo:" + path;
  auto sw = CupSwitch::open(at_ms(0), params, error);
  ASSERT_TRUE(sw) << error;
  emulator->set_ball_in_cup(at_ms(10), true);
  for (std::int64_t t = 0; t <= 60; t += 5) {
    emulator->step(at_ms(t));
    sw->poll(at_ms(t));
  }
  EXPECT_TRUE(sw->ball_in_cup());
  ::unlink(path.c_str());
}

TEST(CupSwitch, AMissingChipIsAClearError) {
  CupSwitchParams params;
  params.chip = "gpiochip-robogame-none";
  std::string error;
  EXPECT_FALSE(CupSwitch::open(at_ms(0), params, error));
  EXPECT_NE(error.find("gpiochip-robogame-none"), std::string::npos) << error;
  params.source = "serial";
  EXPECT_FALSE(CupSwitch::open(at_ms(0), params, error));
  EXPECT_NE(error.find("unknown source 'serial'"), std::string::npos) << error;
}

}  // namespace
}  // namespace robogame::hal::gpio
