#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "test/support/alloc_counter.hpp"
#include "test/unit/drive/harness.hpp"

namespace robogame::hal::drive {
namespace {

using protocol::cia402::DriveState;
using test::DriveRig;
namespace object = protocol::cia402::object;

bool contains(const char* text, const std::string& part) {
  return std::string(text).find(part) != std::string::npos;
}

TEST(DriveBus, BringsUpAllThreeDrivesAndConfiguresThem) {
  DriveRig rig;
  ASSERT_TRUE(rig.ok()) << rig.error;
  ASSERT_TRUE(rig.bring_up()) << rig.bus->error();
  for (std::size_t i = 0; i < kDrives; ++i) {
    const rig::EmulatedDrive& d = rig.emulator->drive(i);
    EXPECT_EQ(d.state(), DriveState::kOperationEnabled);
    EXPECT_EQ(d.nmt_state(), protocol::cia301::NmtState::kOperational);
    EXPECT_EQ(d.object_value(object::kModesOfOperation, 0), 3U);
    EXPECT_EQ(d.object_value(object::kProfileAcceleration, 0), 8000U);
    EXPECT_EQ(d.object_value(object::kQuickStopDeceleration, 0), 20000U);
    EXPECT_EQ(d.object_value(object::kQuickStopOption, 0), 2U);
    EXPECT_EQ(d.object_value(object::kAbortConnectionOption, 0), 3U);
    EXPECT_EQ(d.object_value(object::kProducerHeartbeatTime, 0), 50U);
    EXPECT_EQ(d.object_value(object::kConsumerHeartbeatTime, 1), 0x007F0096U);  // master 0x7F, 150 ms
    EXPECT_EQ(d.object_value(object::kRpdo1Mapping, 2), 0x60FF0020U);
    EXPECT_EQ(d.object_value(object::kTpdo1Mapping, 2), 0x606C0020U);
    EXPECT_EQ(d.object_value(object::kTpdo2Mapping, 1), 0x60640020U);
    EXPECT_EQ(d.object_value(object::kTpdo1Communication, 1), 0x180U + d.node());  // valid again
    EXPECT_EQ(rig.bus->report(i).phase, DrivePhase::kEnabled);
  }
  EXPECT_TRUE(rig.bus->status().ok);
  EXPECT_EQ(rig.bus->counters().sdo_aborts, 0U);
  EXPECT_STREQ(rig.bus->error(), "");
}

TEST(DriveBus, SetpointsReachTheMotorsAndFeedbackComesBack) {
  DriveRig rig;
  ASSERT_TRUE(rig.ok()) << rig.error;
  ASSERT_TRUE(rig.bring_up());
  const std::int32_t start_position = rig.bus->report(0).position_counts;
  rig.setpoints = {1200.0, -600.0, 300.0};
  for (int i = 0; i < 50; ++i) {  // 1 s: ramps of 8000 rpm/s and a 40 ms lag have settled
    rig.tick();
  }
  ASSERT_TRUE(rig.bus->running());
  const WheelFeedback fb = rig.bus->feedback();
  EXPECT_TRUE(fb.valid);
  EXPECT_NEAR(fb.motor_rpm[0], 1200.0, 2.0);
  EXPECT_NEAR(fb.motor_rpm[1], -600.0, 2.0);
  EXPECT_NEAR(fb.motor_rpm[2], 300.0, 2.0);
  EXPECT_EQ(rig.emulator->drive(1).target_velocity(), -600);
  // 1200 rpm = 20 rev/s = 40000 counts/s; after the ramp (0.15 s) and the lag, about 0.8 s of it.
  const std::int32_t travelled = fb.position_counts[0] - start_position;
  EXPECT_GT(travelled, 28000);
  EXPECT_LT(travelled, 40000);
  EXPECT_LT(fb.position_counts[1], 0);
  EXPECT_GE(rig.bus->status().stamp, rig.now - 2 * test::kTick);
}

TEST(DriveBus, SetpointsAreClampedAndNonFiniteOnesSentAsZero) {
  DriveRig rig;
  ASSERT_TRUE(rig.ok()) << rig.error;
  ASSERT_TRUE(rig.bring_up());
  rig.setpoints = {9000.0, -9000.0, 0.0};
  rig.tick();
  EXPECT_EQ(rig.emulator->drive(0).target_velocity(), 4000);
  EXPECT_EQ(rig.emulator->drive(1).target_velocity(), -4000);
  rig.setpoints = {100.0, NAN, 100.0};
  rig.tick();
  EXPECT_EQ(rig.emulator->drive(0).target_velocity(), 0);
  EXPECT_EQ(rig.emulator->drive(2).target_velocity(), 0);
  EXPECT_EQ(rig.bus->counters().bad_setpoints, 1U);
}

TEST(DriveBus, OneDrivesLostHeartbeatStopsTheOtherTwoOnThatTick) {
  DriveRig rig;
  ASSERT_TRUE(rig.ok()) << rig.error;
  ASSERT_TRUE(rig.bring_up());
  rig.setpoints = {1000.0, 1000.0, 1000.0};
  for (int i = 0; i < 25; ++i) {
    rig.tick();
  }
  rig.emulator->drive(1).set_heartbeat_silent(true);  // node 2's heartbeat stops, its TPDOs go on
  int ticks = 0;
  while (rig.bus->running() && ticks < 50) {
    rig.bus->read(rig.now);
    rig.bus->write(rig.now, rig.setpoints);
    rig.emulator->step(rig.now);
    if (!rig.bus->running()) {
      // The very tick the master noticed: the other two got a quick stop and are braking.
      EXPECT_EQ(rig.emulator->drive(0).state(), DriveState::kQuickStopActive);
      EXPECT_EQ(rig.emulator->drive(2).state(), DriveState::kQuickStopActive);
      EXPECT_EQ(rig.emulator->drive(0).target_velocity(), 0);
    }
    rig.now += test::kTick;
    ++ticks;
  }
  ASSERT_FALSE(rig.bus->running());
  // Not before the heartbeat was really stale (150 ms, 50 ms period: the 3rd missing one at the latest).
  EXPECT_GE(ticks, 5);
  EXPECT_LE(ticks, 10);
  EXPECT_FALSE(rig.bus->status().ok);
  EXPECT_NE(rig.bus->stop_causes() & kFaultHeartbeatStale, 0U);
  EXPECT_NE(rig.bus->report(1).causes & kFaultHeartbeatStale, 0U);
  EXPECT_EQ(rig.bus->report(0).causes & kFaultHeartbeatStale, 0U);
  EXPECT_TRUE(contains(rig.bus->error(), "drive node 2")) << rig.bus->error();
  EXPECT_TRUE(contains(rig.bus->error(), "heartbeat stale")) << rig.bus->error();
}

TEST(DriveBus, RecoversOnceTheHeartbeatIsBack) {
  DriveRig rig;
  ASSERT_TRUE(rig.ok()) << rig.error;
  ASSERT_TRUE(rig.bring_up());
  rig.emulator->drive(1).set_heartbeat_silent(true);
  ASSERT_TRUE(rig.run_until([&] { return !rig.bus->running(); }));
  for (int i = 0; i < 50; ++i) {  // 1 s silent: it stays stopped
    rig.tick();
    ASSERT_FALSE(rig.bus->running());
  }
  rig.emulator->drive(1).set_heartbeat_silent(false);
  ASSERT_TRUE(rig.run_until([&] { return rig.bus->running(); })) << rig.bus->error();
  EXPECT_EQ(rig.bus->counters().recoveries, 1U);
  EXPECT_EQ(rig.bus->counters().faults, 1U);
  for (std::size_t i = 0; i < kDrives; ++i) {
    EXPECT_EQ(rig.emulator->drive(i).state(), DriveState::kOperationEnabled);
  }
}

// One judge per fact: the TPDO1s' age is the core's to judge (drives_timeout_s, on status().stamp); the bus
// stops a silent drive for its stale heartbeat only, and meanwhile reports the last TPDO1's stamp as it was.
TEST(DriveBus, SilentDriveIsAHeartbeatFaultAndItsTpdoAgeIsLeftToTheCore) {
  DriveRig rig;
  ASSERT_TRUE(rig.ok()) << rig.error;
  ASSERT_TRUE(rig.bring_up());
  rig.emulator->drive(2).set_silent(true);
  rig.tick();
  const robogame::core::TimePoint last_stamp = rig.bus->status().stamp;
  ASSERT_TRUE(rig.run_until([&] { return !rig.bus->running(); }, 20));
  EXPECT_EQ(rig.bus->report(2).causes, kFaultHeartbeatStale);
  EXPECT_EQ(rig.bus->status().stamp, last_stamp);
  EXPECT_GT(robogame::core::age(rig.now, last_stamp), robogame::core::from_seconds(0.1));
  EXPECT_TRUE(contains(rig.bus->error(), "drive node 3")) << rig.bus->error();
  rig.emulator->drive(2).set_silent(false);
  ASSERT_TRUE(rig.run_until([&] { return rig.bus->running(); })) << rig.bus->error();
}

// The orderly stop is the bus's own: zero setpoints until the wheels stand, then disable operation and
// shutdown, one period each; the caller only steps it.
TEST(DriveBus, OrderlyStopRampsToStandstillThenDisablesEveryDrive) {
  DriveRig rig;
  ASSERT_TRUE(rig.ok()) << rig.error;
  ASSERT_TRUE(rig.bring_up());
  rig.setpoints = {900.0, 900.0, -900.0};
  for (int i = 0; i < 50; ++i) {
    rig.tick();
  }
  ASSERT_GT(rig.emulator->drive(0).velocity_actual(), 800.0);
  int ramp_steps = 0;
  int steps = 0;
  while (!rig.bus->stop_step(rig.now, robogame::core::from_seconds(2.0))) {
    ++steps;
    rig.emulator->step(rig.now);
    if (rig.emulator->drive(0).state() == DriveState::kOperationEnabled) {
      ++ramp_steps;
      EXPECT_EQ(rig.emulator->drive(0).target_velocity(), 0) << "step " << steps;
    }
    rig.now += test::kTick;
    ASSERT_LT(steps, 200);
  }
  rig.emulator->step(rig.now);
  EXPECT_TRUE(rig.bus->disabled());
  EXPECT_GT(ramp_steps, 2) << "the wheels were turning: zero setpoints first";
  for (std::size_t i = 0; i < kDrives; ++i) {
    EXPECT_LT(std::fabs(rig.emulator->drive(i).velocity_actual()), DriveBus::kStandingRpm) << i;
    EXPECT_EQ(rig.emulator->drive(i).state(), DriveState::kReadyToSwitchOn) << i;
  }
  EXPECT_TRUE(rig.bus->stop_step(rig.now, robogame::core::from_seconds(2.0))) << "done stays done";
}

TEST(DriveBus, OrderlyStopDisablesAfterTheRampLimitEvenIfTheWheelsStillTurn) {
  DriveRig rig;
  ASSERT_TRUE(rig.ok()) << rig.error;
  ASSERT_TRUE(rig.bring_up());
  rig.setpoints = {3000.0, 3000.0, 3000.0};
  for (int i = 0; i < 50; ++i) {
    rig.tick();
  }
  const robogame::core::TimePoint first = rig.now;
  while (!rig.bus->stop_step(rig.now, std::chrono::milliseconds(60))) {
    rig.emulator->step(rig.now);
    rig.now += test::kTick;
    ASSERT_LT(rig.now - first, robogame::core::from_seconds(1.0));
  }
  EXPECT_TRUE(rig.bus->disabled());
  // 60 ms of ramp (three or four periods), then the two disable periods.
  EXPECT_LE(rig.now - first, std::chrono::milliseconds(60) + 3 * test::kTick);
}

TEST(DriveBus, OrderlyStopOfABusThatIsNotRunningIsImmediateAndSendsNothing) {
  DriveRig rig;
  ASSERT_TRUE(rig.ok()) << rig.error;
  const std::uint64_t sent = rig.transport->counters().tx_frames;
  EXPECT_TRUE(rig.bus->stop_step(rig.now, robogame::core::from_seconds(0.5)));
  EXPECT_FALSE(rig.bus->disabled());
  EXPECT_EQ(rig.transport->counters().tx_frames, sent);
}

TEST(DriveBus, EmcyStopsAllAndRecovers) {
  DriveRig rig;
  ASSERT_TRUE(rig.ok()) << rig.error;
  ASSERT_TRUE(rig.bring_up());
  rig.emulator->drive(0).send_emcy(0x4310, rig.emulator->pending());  // excess temperature, a warning
  rig.tick();                                                         // the emulator sends it
  rig.bus->read(rig.now);
  EXPECT_FALSE(rig.bus->running());
  EXPECT_NE(rig.bus->stop_causes() & kFaultEmcy, 0U);
  EXPECT_EQ(rig.bus->report(0).last_emcy_code, 0x4310);
  EXPECT_TRUE(contains(rig.bus->error(), "EMCY 0x4310")) << rig.bus->error();
  ASSERT_TRUE(rig.run_until([&] { return rig.bus->running(); })) << rig.bus->error();
  EXPECT_EQ(rig.bus->counters().recoveries, 1U);
}

TEST(DriveBus, DriveFaultIsResetAndReEnabled) {
  DriveRig rig;
  ASSERT_TRUE(rig.ok()) << rig.error;
  ASSERT_TRUE(rig.bring_up());
  rig.setpoints = {500.0, 500.0, 500.0};
  for (int i = 0; i < 10; ++i) {
    rig.tick();
  }
  rig.emulator->drive(1).inject_fault(rig.now, 0x2310, rig.emulator->pending());  // over-current
  ASSERT_TRUE(rig.run_until([&] { return !rig.bus->running(); }, 5));
  EXPECT_NE(rig.bus->stop_causes() & (kFaultEmcy | kFaultDriveFault), 0U);
  ASSERT_TRUE(rig.run_until([&] { return rig.emulator->drive(1).state() == DriveState::kFault; }, 10));
  ASSERT_TRUE(rig.run_until([&] { return rig.bus->running(); })) << rig.bus->error();
  EXPECT_EQ(rig.emulator->drive(1).state(), DriveState::kOperationEnabled);
  EXPECT_EQ(rig.emulator->drive(1).object_value(object::kErrorRegister, 0), 0U);  // fault reset cleared it
}

TEST(DriveBus, BusOffStopsAllAndRecoversAfterTheRestart) {
  DriveRig rig;
  ASSERT_TRUE(rig.ok()) << rig.error;
  ASSERT_TRUE(rig.bring_up());
  rig.setpoints = {800.0, 800.0, 800.0};
  for (int i = 0; i < 10; ++i) {
    rig.tick();
  }
  rig.emulator->set_bus_off(rig.now, true);
  rig.bus->read(rig.now);
  EXPECT_FALSE(rig.bus->running());
  EXPECT_NE(rig.bus->stop_causes() & kFaultBusOff, 0U);
  EXPECT_TRUE(contains(rig.bus->error(), "bus-off")) << rig.bus->error();
  rig.bus->write(rig.now, rig.setpoints);
  rig.emulator->step(rig.now);
  rig.now += test::kTick;
  for (int i = 0; i < 25; ++i) {  // 0.5 s off the bus: the drives' 150 ms consumer timeout stops them too
    rig.tick();
  }
  for (std::size_t i = 0; i < kDrives; ++i) {
    EXPECT_TRUE(rig.emulator->drive(i).master_heartbeat_lost());
    EXPECT_NE(rig.emulator->drive(i).state(), DriveState::kOperationEnabled);
  }
  rig.emulator->set_bus_off(rig.now, false);
  ASSERT_TRUE(rig.run_until([&] { return rig.bus->running(); })) << rig.bus->error();
  EXPECT_EQ(rig.transport->counters().restarts, 1U);
  EXPECT_EQ(rig.bus->counters().recoveries, 1U);
}

TEST(DriveBus, ARebootedDriveIsConfiguredAgain) {
  DriveRig rig;
  ASSERT_TRUE(rig.ok()) << rig.error;
  ASSERT_TRUE(rig.bring_up());
  rig.emulator->drive(2).power_cycle(rig.now);
  ASSERT_TRUE(rig.run_until([&] { return !rig.bus->running(); }, 20));
  EXPECT_EQ(rig.emulator->drive(2).object_value(object::kModesOfOperation, 0), 0U);  // defaults after reboot
  ASSERT_TRUE(rig.run_until([&] { return rig.bus->running(); })) << rig.bus->error();
  EXPECT_EQ(rig.emulator->drive(2).object_value(object::kModesOfOperation, 0), 3U);
  EXPECT_EQ(rig.emulator->drive(2).object_value(object::kTpdo1Mapping, 2), 0x606C0020U);
}

TEST(DriveBus, ADriveThatNeverBootsIsNamed) {
  rig::EmulatedDriveBusParams emu;
  emu.node_ids = {1, 2, 5};  // node 3 is missing (a drive at the wrong id)
  DriveParams params;
  params.boot_timeout = core::from_seconds(0.5);
  DriveRig rig(params, emu);
  ASSERT_TRUE(rig.ok()) << rig.error;
  for (int i = 0; i < 40; ++i) {
    rig.tick();
  }
  EXPECT_FALSE(rig.bus->running());
  EXPECT_FALSE(rig.bus->status().ok);
  EXPECT_EQ(rig.bus->report(2).phase, DrivePhase::kWaitBoot);
  EXPECT_GE(rig.bus->counters().boot_timeouts, 1U);
  EXPECT_TRUE(contains(rig.bus->drive_error(2), "drive node 3")) << rig.bus->drive_error(2);
  EXPECT_TRUE(contains(rig.bus->drive_error(2), "0x703")) << rig.bus->drive_error(2);
  EXPECT_STREQ(rig.bus->drive_error(0), "");
  // The others are configured and enabled, but nothing moves without all three.
  EXPECT_EQ(rig.bus->report(0).phase, DrivePhase::kEnabled);
  rig.setpoints = {500.0, 500.0, 500.0};
  rig.tick();
  EXPECT_EQ(rig.emulator->drive(0).target_velocity(), 0);
}

TEST(DriveBus, AnSdoAbortNamesTheObjectAndTheCode) {
  DriveParams params;
  params.quick_stop_option = 9;  // out of the range the drive accepts
  DriveRig rig(params);
  ASSERT_TRUE(rig.ok()) << rig.error;
  ASSERT_TRUE(rig.run_until([&] { return rig.bus->counters().sdo_aborts > 0; }, 100));
  EXPECT_TRUE(contains(rig.bus->error(), "0x605A:00")) << rig.bus->error();
  EXPECT_TRUE(contains(rig.bus->error(), "0x06090030")) << rig.bus->error();
  EXPECT_FALSE(rig.bus->running());
}

TEST(DriveBus, CheckModeAcceptsAMatchingMappingAndRefusesAnother) {
  DriveParams params;
  params.mapping = MappingMode::kCheck;
  rig::EmulatedDriveBusParams preset;
  preset.drive.preset_mapping = true;
  DriveRig good(params, preset);
  ASSERT_TRUE(good.ok()) << good.error;
  ASSERT_TRUE(good.bring_up()) << good.bus->error();

  DriveRig bad(params);  // the factory mapping: TPDO1 without velocity actual
  ASSERT_TRUE(bad.ok()) << bad.error;
  ASSERT_TRUE(bad.run_until([&] { return bad.bus->counters().bringup_failures > 0; }, 100));
  EXPECT_TRUE(contains(bad.bus->error(), "mapping check")) << bad.bus->error();
  EXPECT_FALSE(bad.bus->running());
}

TEST(DriveBus, EnableSequenceFromEveryDriveState) {
  for (DriveState start :
       {DriveState::kNotReadyToSwitchOn, DriveState::kSwitchOnDisabled, DriveState::kReadyToSwitchOn,
        DriveState::kSwitchedOn, DriveState::kOperationEnabled, DriveState::kQuickStopActive,
        DriveState::kFaultReactionActive, DriveState::kFault}) {
    DriveRig rig;
    ASSERT_TRUE(rig.ok()) << rig.error;
    // Wait until the master starts enabling node 1, then put that drive into `start`.
    ASSERT_TRUE(rig.run_until([&] { return rig.bus->report(0).phase == DrivePhase::kEnabling; }, 200));
    rig.emulator->drive(0).force_state(rig.now, start);
    ASSERT_TRUE(rig.bring_up()) << "from " << protocol::cia402::drive_state_name(start) << ": "
                                << rig.bus->error();
    EXPECT_EQ(rig.emulator->drive(0).state(), DriveState::kOperationEnabled);
  }
}

TEST(DriveBus, ReadAndWriteDoNotAllocateOnceRunning) {
  DriveRig rig;
  ASSERT_TRUE(rig.ok()) << rig.error;
  ASSERT_TRUE(rig.bring_up());
  rig.setpoints = {100.0, 200.0, 300.0};
  test::AllocationScope scope;
  for (int i = 0; i < 50; ++i) {
    rig.bus->read(rig.now);
    rig.bus->write(rig.now, rig.setpoints);
    rig.emulator->step(rig.now);
    rig.now += test::kTick;
  }
  EXPECT_EQ(scope.allocations(), 0U);
  EXPECT_TRUE(rig.bus->running());
}

TEST(DriveBus, ReceiveFiltersCoverOurNodesOnly) {
  DriveParams params;
  params.node_ids = {4, 5, 6};
  const auto filters = DriveBus::receive_filters(params);
  EXPECT_EQ(filters.size(), 15U);
  auto has = [&](std::uint32_t id) {
    for (const auto& f : filters) {
      if ((id & f.mask) == (f.id & f.mask)) {
        return true;
      }
    }
    return false;
  };
  for (std::uint32_t id : {0x084U, 0x185U, 0x286U, 0x584U, 0x706U}) {
    EXPECT_TRUE(has(id)) << std::hex << id;
  }
  for (std::uint32_t id : {0x081U, 0x183U, 0x204U, 0x604U, 0x77FU, 0x080U}) {
    EXPECT_FALSE(has(id)) << std::hex << id;
  }
}

}  // namespace
}  // namespace robogame::hal::drive
