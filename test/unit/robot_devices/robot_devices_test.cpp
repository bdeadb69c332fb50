// RobotDevices against the rig's emulated drives (unix CAN transport), cup switch (FIFO) and URG-04LX (pty),
// stepped with a synthetic clock (or the real one once the laser emulator, which runs in real time, is
// up): bring-up, setpoints reaching the motors only without a stop reason, odometry, the cup level, scans
// reaching the inputs, a missing device reported and reopened with back-off, the bus hanging up, the laser
// unplugged and plugged back, and the orderly stop.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "app/robogame-rig/emulators/cup/emulated_cup.hpp"
#include "app/robogame-rig/emulators/drives/emulated_drive_bus.hpp"
#include "app/robogame-rig/emulators/urg/urg_emulator.hpp"
#include "app/robogame/robot_devices.hpp"
#include "firmware/controller/controller.hpp"
#include "hal/clock/monotonic_clock.hpp"
#include "test/support/alloc_counter.hpp"

namespace robogame::app {
namespace {

using protocol::cia402::DriveState;
constexpr core::Duration kTick = std::chrono::milliseconds(20);

std::string read_first_line(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  return line;
}

class RobotDevicesTest : public ::testing::Test {
 protected:
  RobotDevicesTest() {
    const std::string base = ::testing::TempDir() + "robogame_devices_" + std::to_string(::getpid());
    can_path_ = base + ".can";
    fifo_path_ = base + ".cup";
    laser_path_ = base + ".laser";  // absent unless a test starts the laser emulator
    params_.can.interface = "unix:" + can_path_;
    params_.cup.source = "fifo:" + fifo_path_;
    params_.cup.active_low = false;
    params_.laser.device = laser_path_;
    params_.model = motion::robotino3();
    params_.reopen_min = std::chrono::milliseconds(200);
    params_.reopen_max = std::chrono::milliseconds(800);
  }
  ~RobotDevicesTest() override {
    std::remove(can_path_.c_str());
    std::remove(fifo_path_.c_str());
    if (laser_) {
      laser_->stop();
    }
  }

  void start_emulators() {
    std::string error;
    drives_ = rig::EmulatedDriveBus::listen(can_path_, rig::EmulatedDriveBusParams{}, error);
    ASSERT_TRUE(drives_) << error;
    cup_ = rig::EmulatedCupSwitch::create_fifo(fifo_path_, rig::EmulatedCupParams{}, error);
    ASSERT_TRUE(cup_) << error;
  }

  // The URG emulator at laser_path_ (every step 1.5 m). It runs in real time, so from here on the ticks
  // are paced by the real clock.
  void start_laser() {
    rig::UrgEmulatorParams emulator;  // defaults, but for the link (the struct grows new knobs)
    emulator.link_path = laser_path_;
    laser_ = std::make_unique<rig::UrgEmulator>(emulator, [](std::uint32_t, std::span<std::uint32_t> ranges) {
      for (std::uint32_t& r : ranges) {
        r = 1500;
      }
    });
    ASSERT_TRUE(laser_->start()) << laser_->error();
    real_time_ = true;
    now_ = hal::monotonic_now();
  }

  // Opens the devices. Returns true when the drives and the cup opened (the laser is not asked for).
  bool open_devices() {
    devices_ = std::make_unique<RobotDevices>(params_);
    (void)devices_->open(now_);
    return devices_->health().drive_opens == 1 && devices_->health().cup_opens == 1;
  }

  // One loop tick: read, a core stand-in (outputs_ as set by the test; with `core_` its stop reasons come
  // from the real controller), write, then the emulators.
  void tick() {
    in_.now = now_;
    // With a synthetic clock the helper's opens must not race the ticks: wait for any it was asked for.
    if (!real_time_) {
      EXPECT_TRUE(devices_->wait_for_opener(std::chrono::seconds(10)));
    }
    const std::size_t news = test::thread_allocation_count();
    const std::size_t deletes = test::thread_deallocation_count();
    devices_->read(now_, in_);
    if (core_) {
      controller::Outputs core_out;
      core_->step(in_, core_out);
      out_.stop_reasons = core_out.stop_reasons;
    }
    devices_->write(now_, out_);
    loop_allocations_ += test::thread_allocation_count() - news;
    loop_frees_ += test::thread_deallocation_count() - deletes;
    if (drives_) {
      drives_->step(now_);
    }
    if (cup_) {
      cup_->step(now_);
    }
    if (real_time_) {
      std::this_thread::sleep_for(kTick);
      now_ = hal::monotonic_now();
    } else {
      now_ += kTick;
    }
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
  std::string laser_path_;
  RobotDevicesParams params_;
  std::unique_ptr<rig::EmulatedDriveBus> drives_;
  std::unique_ptr<rig::EmulatedCupSwitch> cup_;
  std::unique_ptr<rig::UrgEmulator> laser_;
  std::unique_ptr<RobotDevices> devices_;
  std::unique_ptr<controller::Controller> core_;
  bool real_time_ = false;
  // operator new / delete calls made inside read() and write(): the loop thread's share.
  std::size_t loop_allocations_ = 0;
  std::size_t loop_frees_ = 0;
  controller::Inputs in_;
  controller::Outputs out_;
  core::TimePoint now_ = core::time_from_ns(10'000'000'000);
};

TEST_F(RobotDevicesTest, SetpointsReachTheMotorsOnlyWithoutAStopReasonAndOdometryFollows) {
  start_emulators();
  ASSERT_TRUE(open_devices());
  ASSERT_TRUE(run_until([&] { return in_.drives.ok; })) << devices_->drive_error();
  EXPECT_FALSE(in_.laser.ok);  // no laser here: the core would keep the robot stopped
  EXPECT_EQ(devices_->health().laser, DeviceState::kMissing);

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
  // About 2 s at 0.2 m/s, less the ramp-up.
  EXPECT_GT(in_.odometry.position.x - start.position.x, 0.3);
  EXPECT_LT(in_.odometry.position.x - start.position.x, 0.45);
  EXPECT_NEAR(in_.odometry.position.y, start.position.y, 0.01);

  // The tick a stop reason appears, the setpoints the drives receive are zero.
  out_.stop_reasons = controller::kStopDrivesStale;
  tick();
  EXPECT_TRUE(all_targets(0));
}

TEST_F(RobotDevicesTest, CupLevelComesFromTheRigFifo) {
  start_emulators();
  ASSERT_TRUE(open_devices());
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
  ASSERT_TRUE(open_devices());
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

TEST_F(RobotDevicesTest, LaserScansReachTheInputsAndAnUnplugStopsTheRobotOnThatTick) {
  start_emulators();
  start_laser();
  ASSERT_TRUE(open_devices());
  core_ = std::make_unique<controller::Controller>(controller::ControllerParams{});
  out_.wheel_rpm = {300.0, -300.0, 300.0};          // what the core stand-in wants while nothing stops it
  out_.stop_reasons = controller::kStopNotStarted;  // until the first tick has run the core
  ASSERT_TRUE(run_until([&] { return out_.stop_reasons == controller::kStopNone; }, 250))
      << "stop reasons 0x" << std::hex << out_.stop_reasons << std::dec << " laser "
      << device_state_name(devices_->health().laser) << " " << hal::urg::to_string(devices_->laser().state());
  EXPECT_EQ(devices_->health().laser, DeviceState::kOk);

  // About a second: scans arrive at 10 Hz as new_scan, each with the emulated 1.5 m on every beam.
  int scans = 0;
  for (int i = 0; i < 50; ++i) {
    tick();
    if (in_.new_scan != nullptr) {
      ++scans;
      EXPECT_EQ(in_.new_scan->count, 682);
      EXPECT_FLOAT_EQ(in_.new_scan->ranges[341], 1.5F);
      EXPECT_EQ(in_.laser.stamp, in_.new_scan->stamp);
    }
  }
  EXPECT_GE(scans, 5);
  // Nothing stops the robot: the setpoints go out (a loaded machine may stall a tick long enough for a
  // stale input now and then, so this waits for it rather than looking at one instant).
  EXPECT_TRUE(run_until([&] { return in_.laser.ok && drives_->drive(0).target_velocity() == 300; }, 100));

  // Unplug: on the tick the laser stops being ok, the core has a laser stop and the drives get zero.
  laser_->unplug();
  bool seen = false;
  for (int i = 0; i < 50 && !seen; ++i) {
    tick();
    if (devices_->health().laser != DeviceState::kOk) {
      seen = true;
      EXPECT_FALSE(in_.laser.ok);
      EXPECT_NE(out_.stop_reasons & controller::kStopLaserStale, 0U);
      EXPECT_TRUE(all_targets(0)) << "the setpoints of the tick that saw the unplug";
    }
  }
  ASSERT_TRUE(seen);
  ASSERT_TRUE(run_until([&] { return devices_->health().laser == DeviceState::kMissing; }, 50));
  for (int i = 0; i < 10; ++i) {
    tick();
  }
  EXPECT_TRUE(all_targets(0));
  ASSERT_TRUE(devices_->wait_for_opener(std::chrono::seconds(10)));
  EXPECT_GE(devices_->laser().counters().open_failures, 1U) << "reopened with back-off while gone";

  // Plugged back: the driver reconnects, scans and setpoints resume.
  laser_->replug();
  ASSERT_TRUE(run_until([&] { return out_.stop_reasons == controller::kStopNone; }, 250))
      << "laser " << device_state_name(devices_->health().laser);
  EXPECT_TRUE(run_until([&] { return drives_->drive(0).target_velocity() == 300; }, 100));
  EXPECT_EQ(devices_->health().laser, DeviceState::kOk);
  EXPECT_EQ(devices_->health().laser_connects, 2U);
  EXPECT_GT(devices_->health().laser_scans, static_cast<std::uint64_t>(scans));
}

// One judge per fact: while the laser stalls, RobotDevices reports what it saw (still streaming, the
// newest scan's stamp) and the core alone decides that the scan is too old, at its own laser_timeout.
// With a timeout the driver's old stale_after (0.25 s) would have masked, 0.6 s here, the robot keeps
// moving until the scan is 0.6 s old.
TEST_F(RobotDevicesTest, OnlyTheCoreJudgesTheLaserStaleAtItsOwnTimeout) {
  params_.laser.scan_timeout = std::chrono::milliseconds(1500);  // the driver closes the port later still
  start_emulators();
  start_laser();
  ASSERT_TRUE(open_devices());
  controller::ControllerParams core_params;
  core_params.laser_timeout = std::chrono::milliseconds(600);
  core_ = std::make_unique<controller::Controller>(core_params);
  out_.wheel_rpm = {300.0, -300.0, 300.0};
  out_.stop_reasons = controller::kStopNotStarted;
  ASSERT_TRUE(run_until([&] { return out_.stop_reasons == controller::kStopNone; }, 250));
  ASSERT_TRUE(run_until([&] { return in_.new_scan != nullptr; }, 50));

  laser_->stall(std::chrono::milliseconds(2000));
  bool judged = false;
  double oldest_moving_s = 0.0;  // the oldest scan age seen on a tick without a laser stop
  for (int i = 0; i < 100 && !judged; ++i) {
    tick();
    const double age_s = core::to_seconds(core::age(now_, in_.laser.stamp));
    if ((out_.stop_reasons & controller::kStopLaserStale) != 0U) {
      judged = true;
      EXPECT_TRUE(in_.laser.ok) << "the adapter reports streaming; the stop is the core's judgement";
      EXPECT_GT(age_s, 0.6);
      EXPECT_EQ(devices_->health().laser, DeviceState::kFault) << "the core's verdict shows in the health";
    } else if (in_.laser.ok) {
      oldest_moving_s = std::max(oldest_moving_s, age_s);
    }
  }
  ASSERT_TRUE(judged);
  EXPECT_GT(oldest_moving_s, 0.4) << "a scan older than the driver's old 0.25 s did not stop the robot";
  tick();
  EXPECT_EQ(devices_->health().laser, DeviceState::kFault);
  EXPECT_TRUE(all_targets(0));
}

// Every device missing at first, then there, then gone, then back: the opens, the closes and the CAN log's
// writer thread all happen off the loop thread, whose read() and write() neither allocate nor free.
TEST_F(RobotDevicesTest, ReopeningDevicesNeitherAllocatesNorFreesOnTheLoopThread) {
  params_.can.log_path = can_path_ + ".log";
  real_time_ = true;  // the laser emulator runs in real time
  now_ = hal::monotonic_now();
  EXPECT_FALSE(open_devices());  // start-up: allocation allowed
  for (int i = 0; i < 5; ++i) {
    tick();
  }
  EXPECT_EQ(devices_->health().drives, DeviceState::kMissing);
  EXPECT_EQ(devices_->health().laser, DeviceState::kMissing);

  start_emulators();
  start_laser();
  auto all_ok = [&] { return in_.drives.ok && in_.cup.ok && in_.laser.ok; };
  ASSERT_TRUE(run_until(all_ok, 500)) << devices_->drive_error();
  const auto log_size = [&] { return std::filesystem::file_size(params_.can.log_path); };
  devices_->log_health();

  drives_.reset();
  laser_->unplug();
  ASSERT_TRUE(run_until(
      [&] {
        return devices_->health().drives == DeviceState::kMissing &&
               devices_->health().laser == DeviceState::kMissing;
      },
      200));
  // The helper flushes and closes the old bus's CAN log on its next open attempt (after reopen_min).
  for (int i = 0; i < 30; ++i) {
    tick();
  }
  const std::uintmax_t before = log_size();
  const std::string first_line = read_first_line(params_.can.log_path);
  EXPECT_FALSE(first_line.empty());

  std::string error;
  drives_ = rig::EmulatedDriveBus::listen(can_path_, rig::EmulatedDriveBusParams{}, error);
  ASSERT_TRUE(drives_) << error;
  laser_->replug();
  ASSERT_TRUE(run_until(all_ok, 500)) << devices_->drive_error();
  EXPECT_EQ(devices_->health().drive_opens, 2U);
  EXPECT_EQ(devices_->health().laser_connects, 2U);

  EXPECT_EQ(loop_allocations_, 0U);
  EXPECT_EQ(loop_frees_, 0U);

  // The reopened transport appended to the CAN log instead of truncating it.
  devices_.reset();  // flushes the log
  EXPECT_GT(log_size(), before);
  EXPECT_EQ(read_first_line(params_.can.log_path), first_line);
  std::remove(params_.can.log_path.c_str());
}

TEST_F(RobotDevicesTest, OrderlyStopRampsToZeroThenDisablesEveryDrive) {
  start_emulators();
  ASSERT_TRUE(open_devices());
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
