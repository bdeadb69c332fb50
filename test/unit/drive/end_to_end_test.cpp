// End to end over the rig's transport: the master opens "unix:/path" exactly as the service would, the
// emulated drives listen there, and every frame is mirrored to a candump log. The run goes through bring-up,
// a velocity profile and every fault the master handles (lost heartbeat, silent drive, EMCY, drive fault,
// bus-off); the test then checks the log's frames.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "app/robogame-rig/emulators/drives/emulated_drive_bus.hpp"
#include "hal/drive/drive_bus.hpp"

namespace robogame::hal::drive {
namespace {

using protocol::cia402::DriveState;
constexpr core::Duration kTick = std::chrono::milliseconds(20);

struct LogLine {
  std::string stamp;
  std::string frame;  // "201#0F00E8030000"
};

std::vector<LogLine> read_log(const std::string& path) {
  std::vector<LogLine> lines;
  std::ifstream in(path);
  std::string line;
  const std::regex format(R"(^\((\d+\.\d{6})\) can0 (([0-9A-F]{3}|[0-9A-F]{8})#([0-9A-F]{2}){0,8})$)");
  while (std::getline(in, line)) {
    std::smatch m;
    EXPECT_TRUE(std::regex_match(line, m, format)) << "not candump format: " << line;
    if (m.size() > 2) {
      lines.push_back({m[1], m[2]});
    }
  }
  return lines;
}

std::string stamp_of(core::TimePoint t) {
  char buf[32];
  const std::int64_t ns = core::to_ns(t);
  std::snprintf(buf, sizeof buf, "%lld.%06lld", static_cast<long long>(ns / 1'000'000'000),
                static_cast<long long>((ns % 1'000'000'000) / 1000));
  return buf;
}

class EndToEnd : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string base = ::testing::TempDir() + "robogame_e2e_" + std::to_string(::getpid());
    socket_path_ = base + ".sock";
    log_path_ = base + ".candump.log";
    std::string error;
    emulator_ = rig::EmulatedDriveBus::listen(socket_path_, rig::EmulatedDriveBusParams{}, error);
    ASSERT_TRUE(emulator_) << error;
    can::CanParams can_params;
    can_params.interface = "unix:" + socket_path_;
    can_params.log_path = log_path_;
    transport_ = can::CanTransport::open(can_params, DriveBus::receive_filters(params_), error);
    ASSERT_TRUE(transport_) << error;
    bus_ = std::make_unique<DriveBus>(params_, *transport_);
  }
  void TearDown() override { std::remove(log_path_.c_str()); }

  void tick() {
    bus_->read(now_);
    if (was_running_ && !bus_->running()) {
      stop_ticks_.push_back(now_);
    }
    was_running_ = bus_->running();
    bus_->write(now_, setpoints_);
    emulator_->step(now_);
    now_ += kTick;
  }
  bool run_until(const std::function<bool()>& pred, int limit = 500) {
    for (int i = 0; i < limit && !pred(); ++i) {
      tick();
    }
    return pred();
  }
  bool stopped() {
    return run_until([this] { return !bus_->running(); }, 100);
  }
  bool recovered() {
    return run_until([this] { return bus_->running(); }, 300);
  }

  DriveParams params_;
  std::string socket_path_;
  std::string log_path_;
  std::unique_ptr<rig::EmulatedDriveBus> emulator_;
  std::unique_ptr<can::CanTransport> transport_;
  std::unique_ptr<DriveBus> bus_;
  core::TimePoint now_ = core::time_from_ns(5'000'000'000);
  std::array<double, 3> setpoints_{};
  bool was_running_ = false;
  std::vector<core::TimePoint> stop_ticks_;
};

TEST_F(EndToEnd, BringUpProfileAndEveryFaultInTheCandumpLog) {
  ASSERT_TRUE(recovered()) << bus_->error();

  // Velocity profile: ramp to 1000 rpm in 1 s, hold, reverse to -500, stop.
  for (int i = 0; i <= 50; ++i) {
    const double v = 20.0 * i;
    setpoints_ = {v, -v, v};
    tick();
  }
  for (int i = 0; i < 25; ++i) {
    tick();
  }
  EXPECT_NEAR(bus_->feedback().motor_rpm[0], 1000.0, 2.0);
  EXPECT_NEAR(bus_->feedback().motor_rpm[1], -1000.0, 2.0);
  setpoints_ = {-500.0, 500.0, -500.0};
  for (int i = 0; i < 40; ++i) {
    tick();
  }
  EXPECT_NEAR(bus_->feedback().motor_rpm[2], -500.0, 2.0);
  setpoints_ = {0.0, 0.0, 0.0};
  for (int i = 0; i < 20; ++i) {
    tick();
  }
  EXPECT_NEAR(bus_->feedback().motor_rpm[0], 0.0, 1.0);
  setpoints_ = {300.0, 300.0, 300.0};

  // 1. Node 2's heartbeat stops.
  emulator_->drive(1).set_heartbeat_silent(true);
  ASSERT_TRUE(stopped());
  EXPECT_NE(bus_->stop_causes() & kFaultHeartbeatStale, 0U);
  emulator_->drive(1).set_heartbeat_silent(false);
  ASSERT_TRUE(recovered()) << bus_->error();

  // 2. Node 3 falls silent altogether.
  emulator_->drive(2).set_silent(true);
  ASSERT_TRUE(stopped());
  EXPECT_NE(bus_->stop_causes() & kFaultHeartbeatStale, 0U);
  for (int i = 0; i < 10; ++i) {
    tick();
  }
  emulator_->drive(2).set_silent(false);
  ASSERT_TRUE(recovered()) << bus_->error();

  // 3. Node 1 sends an EMCY (0x4310, excess temperature).
  emulator_->drive(0).send_emcy(0x4310, emulator_->pending());
  ASSERT_TRUE(stopped());
  EXPECT_NE(bus_->stop_causes() & kFaultEmcy, 0U);
  ASSERT_TRUE(recovered()) << bus_->error();

  // 4. Node 2 faults (0x2310, over-current): fault reaction, fault, reset by the master.
  emulator_->drive(1).inject_fault(now_, 0x2310, emulator_->pending());
  ASSERT_TRUE(stopped());
  ASSERT_TRUE(recovered()) << bus_->error();

  // 5. Bus-off for half a second, then the controller restarts.
  emulator_->set_bus_off(now_, true);
  ASSERT_TRUE(stopped());
  EXPECT_NE(bus_->stop_causes() & kFaultBusOff, 0U);
  for (int i = 0; i < 25; ++i) {
    tick();
  }
  emulator_->set_bus_off(now_, false);
  ASSERT_TRUE(recovered()) << bus_->error();
  for (int i = 0; i < 10; ++i) {
    tick();
  }
  EXPECT_EQ(bus_->counters().faults, 5U);
  EXPECT_EQ(bus_->counters().recoveries, 5U);
  ASSERT_EQ(stop_ticks_.size(), 5U);

  ASSERT_TRUE(transport_->flush_log());
  EXPECT_EQ(transport_->counters().log_dropped, 0U);
  const std::vector<LogLine> log = read_log(log_path_);
  ASSERT_GT(log.size(), 1000U);
  std::multiset<std::string> frames;
  for (const LogLine& l : log) {
    frames.insert(l.frame);
  }
  auto seen = [&](const std::string& f) { return frames.count(f) > 0; };
  // Bring-up, hand-written from the CiA 301 / 402 tables.
  for (const char* f : {
           "000#8101",
           "000#8102",
           "000#8103",  // NMT reset node 1, 2, 3
           "701#00",
           "702#00",
           "703#00",                // boot-up
           "601#2F60600003000000",  // 0x6060:00 = 3 (1 byte)
           "581#6060600000000000",  // its download acknowledge
           "602#2B17100032000000",  // 0x1017:00 = 50 ms (2 bytes)
           "603#2316100196007F00",  // 0x1016:01 = node 0x7F, 150 ms (4 bytes)
           "601#2300140101020080",  // 0x1400:01 = 0x80000201: RPDO1 invalid while remapping
           "601#2F00160000000000",  // 0x1600:00 = 0
           "601#2300160110004060",  // 0x1600:01 = 0x60400010 (controlword, 16 bits)
           "601#230016022000FF60",  // 0x1600:02 = 0x60FF0020 (target velocity, 32 bits)
           "601#2F00160002000000",  // 0x1600:00 = 2
           "601#2300140101020000",  // 0x1400:01 = 0x201: valid again
           "601#2300180181010080",  // 0x1800:01 = 0x80000181: TPDO1 invalid
           "602#23001A0220006C60",  // 0x1A00:02 = 0x606C0020 (velocity actual, 32 bits)
           "603#2F00180201000000",  // 0x1800:02 = 1 (every SYNC)
           "602#2300180182010000",  // 0x1800:01 = 0x182: TPDO1 valid
           "603#23011A0120006460",  // 0x1A01:01 = 0x60640020 (position actual)
           "000#0101",
           "000#0102",
           "000#0103",          // NMT start
           "201#060000000000",  // shutdown
           "201#070000000000",  // switch on
           "201#0F0000000000",  // enable operation
           "77F#05",            // master heartbeat
           "080#",              // SYNC
           "701#05",            // drive heartbeat, operational
       }) {
    EXPECT_TRUE(seen(f)) << f;
  }
  // The profile: 1000 rpm = 0x03E8 on node 1, -1000 = 0xFFFFFC18 on node 2.
  EXPECT_TRUE(seen("201#0F00E8030000"));
  EXPECT_TRUE(seen("202#0F0018FCFFFF"));
  // TPDO1 at operation enabled (statusword 0x0637: remote + target reached), velocity actual 1000.
  EXPECT_TRUE(seen("181#3706E8030000"));
  // Faults: quick stop, the EMCYs, the fault reset edge, bus-off and restart error frames.
  EXPECT_TRUE(seen("081#1043010000000000"));
  EXPECT_TRUE(seen("082#1023010000000000"));
  EXPECT_TRUE(seen("202#800000000000"));
  EXPECT_TRUE(seen("20000040#0000000000000000"));
  EXPECT_TRUE(seen("20000100#0000000000000000"));
  // On each stop tick, all three drives were sent the quick stop.
  for (core::TimePoint t : stop_ticks_) {
    const std::string s = stamp_of(t);
    int quick_stops = 0;
    for (const LogLine& l : log) {
      if (l.stamp == s &&
          (l.frame == "201#020000000000" || l.frame == "202#020000000000" || l.frame == "203#020000000000")) {
        ++quick_stops;
      }
    }
    EXPECT_EQ(quick_stops, 3) << "stop at " << s;
  }
}

}  // namespace
}  // namespace robogame::hal::drive
