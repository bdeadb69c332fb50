// RobotDevices against the rig's emulated drives (unix CAN transport) and cup switch (FIFO), stepped with
// a synthetic clock: bring-up, setpoints reaching the motors only without a stop reason, odometry, the cup
// level, a missing device reported and reopened with back-off, the bus hanging up, and the orderly stop.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>

#include "app/robogame-rig/emulators/cup/emulated_cup.hpp"
#include "app/robogame-rig/emulators/drives/emulated_drive_bus.hpp"
#include "app/robogame/robot_devices.hpp"

namespace robogame::app {
namespace {

using protocol::cia402::DriveState;
constexpr core::Duration kTick = std::chrono::milliseconds(20);

class RobotDevicesTest : public ::testing::Test {
 protected:
  RobotDevicesTest() {
    const std::string base = ::testing::TempDir() + "robogame_devices_" + std::to_string(::getpid());
    can_path_ = base + ".can";
    fifo_path_ = base + ".cup";
    params_.can.interface = "unix:" + can_path_;
    params_.cup.source = "fifo:" + fifo_path_;
    params_.cup.active_low = false;
    params_.model = motion::robotino3();
    params_.reopen_min = std::chrono::milliseconds(200);
    params_.reopen_max = std::chrono::milliseconds(800);
  }
  ~RobotDevicesTest() override {
    std::remove(can_path_.c_str());
    std::remove(fifo_path_.c_str());
  }

  void start_emulators() {
    std::string error;
    drives_ = rig::EmulatedDriveBus::listen(can_path_, rig::EmulatedDriveBusParams{}, error);
    ASSERT_TRUE(drives_) << error;
    cup_ = rig::EmulatedCupSwitch::create_fifo(fifo_path_, rig::EmulatedCupParams{}, error);
    ASSERT_TRUE(cup_) << error;
  }

  // One loop tick: read, a core stand-in (outputs_ as set by the test), write, then the emulators.
  void tick() {
    devices_->read(now_, in_);
    devices_->write(now_, out_);
    if (drives_) {
      drives_->step(now_);
    }
    if (cup_) {
      cup_->step(now_);
    }
    now_ += kTick;
  }
  bool run_until(const std::function<bool()>& pred, int limit = 300) {
    for (int i = 0; i < limit && !pred(); ++i) {
      tick();
    }
    return pred();
  }
  bool all_targets(std::int32_t rpm) const {
    for (std::size_t i = 0; i < 3; ++i) {
      if (drives_->drive(i).target_velocity() != rpm) {
        return false;
      }
    }
    return true;
  }

  std::string can_path_;
  std::string fifo_path_;
  RobotDevicesParams params_;
  std::unique_ptr<rig::EmulatedDriveBus> drives_;
  std::unique_ptr<rig::EmulatedCupSwitch> cup_;
  std::unique_ptr<RobotDevices> devices_;
  controller::Inputs in_;
  controller::Outputs out_;
  core::TimePoint now_ = core::time_from_ns(10'000'000'000);
};

TEST_F(RobotDevicesTest, SetpointsReachTheMotorsOnlyWithoutAStopReasonAndOdometryFollows) {
  start_emulators();
  devices_ = std::make_unique<RobotDevices>(params_);
  ASSERT_TRUE(devices_->open(now_));
  ASSERT_TRUE(run_until([&] { return in_.drives.ok; })) << devices_->drive_error();
  EXPECT_FALSE(in_.laser.ok);  // no laser adapter yet: the core keeps the robot stopped

  // 0.2 m/s forward as the core would command it.
  out_.command = {0.2, 0.0, 0.0};
  out_.wheel_rpm = motion::wheels_from_twist(params_.model, out_.command);
  out_.stop_reasons = controller::kStopLaserStale;
  for (int i = 0; i < 10; ++i) {
    tick();
  }
  EXPECT_TRUE(all_targets(0)) << "a stop reason must give zero setpoints";
  EXPECT_GE(devices_->health().stopped_ticks, 10U);

  out_.stop_reasons = controller::kStopNone;
  const core::Pose2 start = in_.odometry;
  for (int i = 0; i < 100; ++i) {  // 2 s
    tick();
  }
  EXPECT_EQ(drives_->drive(0).target_velocity(), static_cast<std::int32_t>(std::lround(out_.wheel_rpm[0])));
  EXPECT_NE(drives_->drive(0).target_velocity(), 0);
  EXPECT_NEAR(in_.measured_twist.vx, 0.2, 0.01);
  EXPECT_NEAR(in_.measured_twist.vy, 0.0, 0.01);
  // About 2 s at 0.2 m/s, less the ramp-up.
  EXPECT_GT(in_.odometry.position.x - start.position.x, 0.3);
  EXPECT_LT(in_.odometry.position.x - start.position.x, 0.45);
  EXPECT_NEAR(in_.odometry.position.y, start.position.y, 0.01);

  // The tick a stop reason appears, the setpoints the drives receive are zero.
  out_.stop_reasons = controller::kStopDeviceFault;
  tick();
  EXPECT_TRUE(all_targets(0));
}

TEST_F(RobotDevicesTest, CupLevelIsDebouncedFromTheRigFifo) {
  start_emulators();
  devices_ = std::make_unique<RobotDevices>(params_);
  ASSERT_TRUE(devices_->open(now_));
  tick();
  EXPECT_TRUE(in_.cup.ok);
  EXPECT_FALSE(in_.ball_in_cup);
  cup_->set_ball_in_cup(now_, true);
  ASSERT_TRUE(run_until([&] { return in_.ball_in_cup; }, 10));
  cup_->set_ball_in_cup(now_, false);
  ASSERT_TRUE(run_until([&] { return !in_.ball_in_cup; }, 10));
  EXPECT_GT(devices_->health().cup_events, 2U);  // the bounces arrived as edges
}

TEST_F(RobotDevicesTest, MissingDevicesAreReportedAndReopenedWithBackoff) {
  devices_ = std::make_unique<RobotDevices>(params_);
  EXPECT_FALSE(devices_->open(now_));
  tick();
  EXPECT_FALSE(in_.drives.ok);
  EXPECT_FALSE(in_.cup.ok);
  EXPECT_EQ(devices_->health().drives, DeviceState::kMissing);
  EXPECT_EQ(devices_->health().cup, DeviceState::kMissing);

  start_emulators();
  ASSERT_TRUE(run_until([&] { return in_.drives.ok && in_.cup.ok; })) << devices_->drive_error();
  EXPECT_EQ(devices_->health().drive_opens, 1U);
  EXPECT_EQ(devices_->health().cup_opens, 1U);
  EXPECT_EQ(devices_->health().drives, DeviceState::kOk);
}

TEST_F(RobotDevicesTest, BusHangingUpStopsAndReconnectsToTheNextRig) {
  start_emulators();
  devices_ = std::make_unique<RobotDevices>(params_);
  ASSERT_TRUE(devices_->open(now_));
  out_.wheel_rpm = {500.0, -500.0, 0.0};
  ASSERT_TRUE(run_until([&] { return in_.drives.ok; })) << devices_->drive_error();

  drives_.reset();  // the rig goes away
  ASSERT_TRUE(run_until([&] { return devices_->health().drives == DeviceState::kMissing; }, 20));
  EXPECT_FALSE(in_.drives.ok);

  std::string error;
  drives_ = rig::EmulatedDriveBus::listen(can_path_, rig::EmulatedDriveBusParams{}, error);
  ASSERT_TRUE(drives_) << error;
  ASSERT_TRUE(run_until([&] { return in_.drives.ok; })) << devices_->drive_error();
  EXPECT_EQ(devices_->health().drive_opens, 2U);
  EXPECT_GE(devices_->health().drive_faults, 1U);
}

TEST_F(RobotDevicesTest, OrderlyStopRampsToZeroThenDisablesEveryDrive) {
  start_emulators();
  devices_ = std::make_unique<RobotDevices>(params_);
  ASSERT_TRUE(devices_->open(now_));
  ASSERT_TRUE(run_until([&] { return in_.drives.ok; })) << devices_->drive_error();
  out_.wheel_rpm = {800.0, 800.0, 800.0};
  for (int i = 0; i < 50; ++i) {
    tick();
  }
  ASSERT_GT(drives_->drive(0).velocity_actual(), 700.0);

  int steps = 0;
  while (!devices_->shutdown_step(now_) && steps < 100) {
    drives_->step(now_);
    now_ += kTick;
    ++steps;
  }
  drives_->step(now_);
  EXPECT_LT(steps, 100);
  EXPECT_TRUE(devices_->drives_disabled());
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(drives_->drive(i).velocity_actual()), 1.0) << "drive " << i;
    EXPECT_EQ(drives_->drive(i).target_velocity(), 0) << "drive " << i;
    EXPECT_EQ(drives_->drive(i).state(), DriveState::kReadyToSwitchOn) << "drive " << i;
  }
}

TEST_F(RobotDevicesTest, OrderlyStopWithoutDrivesIsImmediate) {
  devices_ = std::make_unique<RobotDevices>(params_);
  EXPECT_FALSE(devices_->open(now_));
  EXPECT_TRUE(devices_->shutdown_step(now_));
  EXPECT_FALSE(devices_->drives_disabled());
}

}  // namespace
}  // namespace robogame::app
