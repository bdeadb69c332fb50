#include <gtest/gtest.h>

#include "firmware/controller/controller.hpp"

namespace robogame::controller {
namespace {

Inputs fresh_inputs(core::TimePoint now) {
  Inputs in;
  in.now = now;
  in.laser = {true, now};
  in.drives = {true, now};
  in.cup = {true, now};
  return in;
}

TEST(Controller, FreshInputsGiveNoStopReason) {
  Controller c{ControllerParams{}};
  Outputs out;
  c.step(fresh_inputs(core::time_from_ns(1'000'000'000)), out);
  EXPECT_EQ(out.stop_reasons, kStopNone);
}

TEST(Controller, EachStaleInputStopsOnTheSameTick) {
  const ControllerParams params;
  Controller c{params};
  const core::TimePoint now = core::time_from_ns(10'000'000'000);
  Outputs out;

  Inputs in = fresh_inputs(now);
  in.laser.stamp = now - params.laser_timeout - core::Duration(1);
  c.step(in, out);
  EXPECT_EQ(out.stop_reasons, kStopLaserStale);
  EXPECT_EQ(out.command, core::Twist2{});

  in = fresh_inputs(now);
  in.drives.ok = false;
  c.step(in, out);
  EXPECT_EQ(out.stop_reasons, kStopDrivesStale);

  in = fresh_inputs(now);
  in.loop_overrun = true;
  c.step(in, out);
  EXPECT_EQ(out.stop_reasons, kStopLoopOverrun);
}

}  // namespace
}  // namespace robogame::controller
