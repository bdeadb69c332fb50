// A scripted game through the real controller and the service's device set (RobotDevices, its head
// path only), with the head on the emulated HT16K33: the expressions are read back from the chip's
// registers, and the head's part of a tick neither allocates nor writes more than one frame.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "app/face/face_file.hpp"
#include "app/robogame-rig/emulators/head/emulated_head.hpp"
#include "app/robogame/robot_devices.hpp"
#include "firmware/controller/controller.hpp"
#include "test/support/alloc_counter.hpp"

namespace robogame {
namespace {

constexpr std::int64_t kTickMs = 20;

core::TimePoint at_ms(std::int64_t ms) {
  return core::time_from_ns(1'000'000'000 + ms * 1'000'000);
}

// What the scripted world does at a time: where the person stands (0 = nobody), the cup, faults.
struct Script {
  double person_m = 0.0;
  bool ball_in_cup = true;
  bool cup_ok = true;
  bool paused = false;
};

struct HeadGame {
  HeadGame() {
    EXPECT_TRUE(face_file::parse_face_text(face_file::builtin_face_text(), params.face).empty());
    std::string error;
    chip = rig::EmulatedHead::listen(path, error);
    EXPECT_TRUE(chip) << error;
    app::RobotDevicesParams p;
    p.can.interface = "unix:/nonexistent/can.sock";  // never opened: only write()'s head path runs
    p.head.device = "unix:" + path;
    p.head.brightness = 3;
    devices = std::make_unique<app::RobotDevices>(p);
    controller = std::make_unique<controller::Controller>(params);
    decoder = std::make_unique<rig::ExpressionDecoder>(params.face);
  }

  // One tick at `ms` of the script: the core, the head's write, the chip, the decoder.
  void tick(std::int64_t ms, const Script& s) {
    const core::TimePoint now = at_ms(ms);
    controller::Inputs in;
    in.now = now;
    in.laser = {true, now};
    in.drives = {true, now};
    in.cup = {s.cup_ok, now};
    in.ball_in_cup = s.ball_in_cup;
    in.operator_hold = s.paused;
    perception::PersonEstimate person;
    if (s.person_m > 0.0) {
      person.track_id = 7;
      person.position = {s.person_m, 0.0};
      person.heading = 3.14159;  // facing the robot
      person.stamp = now;
      in.person = &person;
    }
    const std::size_t allocations = test::thread_allocation_count();
    const std::size_t frees = test::thread_deallocation_count();
    const auto started = std::chrono::steady_clock::now();
    controller->step(in, out);
    devices->write(now, out);
    const auto head_work = std::chrono::steady_clock::now() - started;
    loop_allocations += test::thread_allocation_count() - allocations;
    loop_frees += test::thread_deallocation_count() - frees;
    max_tick_work = std::max(max_tick_work, head_work);
    max_stop_reasons |= out.stop_reasons;

    const std::uint64_t before = chip->counters().ram_writes;
    chip->step();
    max_ram_writes_per_tick = std::max(max_ram_writes_per_tick, chip->counters().ram_writes - before);
    if (decoder->update(chip->shown())) {
      sequence.emplace_back(decoder->expression());
    }
  }

  void run(std::int64_t from_ms, std::int64_t to_ms, const Script& s) {
    for (std::int64_t ms = from_ms; ms < to_ms; ms += kTickMs) {
      tick(ms, s);
    }
  }

  const std::string path = "/tmp/robogame-head-game-" + std::to_string(::getpid()) + ".sock";
  controller::ControllerParams params;
  std::unique_ptr<rig::EmulatedHead> chip;
  std::unique_ptr<app::RobotDevices> devices;
  std::unique_ptr<controller::Controller> controller;
  std::unique_ptr<rig::ExpressionDecoder> decoder;
  controller::Outputs out;
  std::vector<std::string> sequence;
  std::size_t loop_allocations = 0;
  std::size_t loop_frees = 0;
  std::uint64_t max_ram_writes_per_tick = 0;
  std::uint32_t max_stop_reasons = 0;
  std::chrono::steady_clock::duration max_tick_work{};
};

TEST(HeadGame, TheChipShowsTheExpressionsOfAScriptedGame) {
  HeadGame g;
  g.run(0, 100, {});                                           // nobody there: roaming
  g.run(100, 4000, {.person_m = 1.0});                         // found, approached: the robot offers the ball
  g.run(4000, 9000, {.person_m = 0.9, .ball_in_cup = false});  // taken, evaluated close
  g.run(9000, 12000, {.person_m = 1.8, .ball_in_cup = false});  // the player steps back: far
  g.run(12000, 30000, {.person_m = 1.8});  // returned; roams again (resting 10 s after the game)
  g.run(30000, 36000, {.person_m = 0.9, .ball_in_cup = false});  // a second game starts ...
  g.run(36000, 44000, {.ball_in_cup = false});  // ... and the player walks off: lost after 5 s
  g.run(44000, 46000, {.ball_in_cup = false, .cup_ok = false});  // the cup switch fails
  g.run(46000, 48000, {});
  g.run(48000, 50000, {.paused = true});  // the operator pauses
  g.run(50000, 51000, {});

  const std::vector<std::string> expected = {"looking",  "surprised", "offering", "taken",     "eager",
                                             "watching", "delighted", "looking",  "surprised", "offering",
                                             "taken",    "eager",     "lonely",   "looking",   "fault",
                                             "looking",  "sleeping",  "looking"};
  EXPECT_EQ(g.sequence, expected);
  EXPECT_EQ(g.chip->registers().dimming, 3);
  EXPECT_EQ(g.chip->counters().masters, 1U);

  // Bounded: at most one frame per tick, only when it changed (each change of the core's frame once).
  EXPECT_LE(g.max_ram_writes_per_tick, 1U);
  EXPECT_EQ(g.chip->counters().ram_writes, 1U + g.out.face.changes) << "the set-up's blank, then each change";
  EXPECT_EQ(g.loop_allocations, 0U);
  EXPECT_EQ(g.loop_frees, 0U);
  ::testing::Test::RecordProperty(
      "max_step_and_write_us",
      static_cast<int>(std::chrono::duration_cast<std::chrono::microseconds>(g.max_tick_work).count()));
}

TEST(HeadGame, ALostHeadIsNeverAStopAndComesBack) {
  HeadGame g;
  g.run(0, 2000, {});
  EXPECT_EQ(g.devices->health().head, app::DeviceState::kOk);
  g.chip->set_unplugged(true);
  g.run(2000, 6000, {});
  EXPECT_EQ(g.devices->health().head, app::DeviceState::kMissing);
  EXPECT_GE(g.devices->health().head_failures, 1U);
  EXPECT_EQ(g.max_stop_reasons, 0U) << "the core never stops for the head";
  g.chip->set_unplugged(false);
  g.run(6000, 9000, {});
  EXPECT_EQ(g.devices->health().head, app::DeviceState::kOk);
  EXPECT_EQ(g.chip->shown(), g.out.face.bitmap) << "reopened and showing the current frame";
  EXPECT_EQ(g.max_stop_reasons, 0U);
}

}  // namespace
}  // namespace robogame
