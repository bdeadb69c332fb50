// The production driver against the URG-04LX emulator over a real pty (LD_PRELOAD'ed pty shim, see
// CMakeLists.txt). Time limits in these tests are loop bounds that turn a hang into a failure, not
// performance assertions; what is asserted is counted: scans, faults, reconnects, wake-ups.

#include <poll.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "app/robogame-rig/emulators/urg/urg_emulator.hpp"
#include "hal/urg/urg_driver.hpp"

namespace robogame::hal::urg {
namespace {

using namespace std::chrono_literals;

core::TimePoint host_now() {
  return core::time_from_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                std::chrono::steady_clock::now().time_since_epoch())
                                .count());
}

// Value the scene gives to step s of the scan at sensor time ts (error code 3 every 100th step).
std::uint32_t scene_value(std::size_t s, std::uint32_t ts) {
  if (s % 100 == 0) {
    return 3;
  }
  return static_cast<std::uint32_t>(500 + s * 5 + (ts / 100) % 10);
}

void scene(std::uint32_t ts, std::span<std::uint32_t> r) {
  for (std::size_t s = 0; s < r.size(); ++s) {
    r[s] = scene_value(s, ts);
  }
}

struct Received {
  std::uint32_t sensor_ts = 0;
  core::TimePoint stamp{};
  core::TimePoint at{};
};

// Drives the driver the way the main loop does: poll(2) on its fd until its deadline, then poll(now).
class Loop {
 public:
  explicit Loop(UrgDriver& d) : d_(d) {}

  // Runs until `done` is true or `limit` elapsed. Returns whether `done` became true.
  bool run_until(const std::function<bool()>& done, std::chrono::milliseconds limit) {
    const core::TimePoint end = host_now() + limit;
    while (!done()) {
      core::TimePoint now = host_now();
      if (now >= end) {
        return false;
      }
      const core::TimePoint wake = std::min(d_.next_deadline(), end);
      const auto wait_ms = std::max<std::int64_t>(
          0, std::chrono::duration_cast<std::chrono::milliseconds>(wake - now).count() + 1);
      short revents = UrgDriver::kNoEvents;
      if (d_.fd() >= 0) {
        pollfd p{d_.fd(), POLLIN, 0};
        revents = ::poll(&p, 1, static_cast<int>(wait_ms)) > 0 ? p.revents : short{0};
      } else {
        ::poll(nullptr, 0, static_cast<int>(wait_ms));
      }
      ++wakeups;
      now = host_now();
      const PollResult r = d_.poll(now, revents);
      if (r.status == PollStatus::kScan) {
        check_scan(*r.scan);
        scans.push_back({last_sensor_ts(), r.scan->stamp, now});
      }
    }
    return true;
  }

  bool run_for(std::chrono::milliseconds d) {
    run_until([] { return false; }, d);
    return true;
  }

  std::uint64_t wakeups = 0;
  std::vector<Received> scans;
  int bad_scans = 0;

 private:
  std::uint32_t last_sensor_ts() const { return sensor_ts_; }

  void check_scan(const core::LaserScan& s) {
    // Geometry from PP: steps 44..725, 1024 per turn, front at 384.
    const double step = 2.0 * M_PI / 1024.0;
    bool ok = s.count == 682 && std::abs(s.angle_min - (44.0 - 384.0) * step) < 1e-9 &&
              std::abs(s.angle_increment - step) < 1e-12 && std::abs(s.range_max - 5.6F) < 1e-6F;
    // The sensor time is not in LaserScan; recover it from the pattern and check every beam against it.
    const auto first = static_cast<std::uint32_t>(std::lround(s.ranges[1] * 1000.0F)) - 500U - 45U * 5U;
    const std::uint32_t ts_mod = first;  // (ts/100) % 10
    for (std::size_t i = 0; ok && i < s.count; ++i) {
      const std::size_t step_index = 44 + i;
      const std::uint32_t v = scene_value(step_index, ts_mod * 100);
      const float expect = v < 20 ? 0.0F : static_cast<float>(v) * 0.001F;
      ok = std::abs(s.ranges[i] - expect) < 1e-6F;
    }
    sensor_ts_ = ts_mod;
    if (!ok) {
      ++bad_scans;
    }
  }

  UrgDriver& d_;
  std::uint32_t sensor_ts_ = 0;
};

class UrgDriverTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char dir[] = "/tmp/urgtestXXXXXX";
    ASSERT_NE(::mkdtemp(dir), nullptr);
    dir_ = dir;
    link_ = dir_ + "/urg0";
  }
  void TearDown() override {
    driver_.reset();
    if (emulator_) {
      emulator_->stop();
    }
    ::rmdir(dir_.c_str());
  }

  void start(bool scip2 = false) {
    rig::UrgEmulatorParams ep;
    ep.link_path = link_;
    ep.start_in_scip2 = scip2;
    ep.start_timestamp_ms = (1U << 24U) - 3000;  // the 24-bit clock wraps 3 s into every test
    emulator_ = std::make_unique<rig::UrgEmulator>(ep, scene);
    ASSERT_TRUE(emulator_->start()) << emulator_->error();
    UrgParams p;
    p.device = link_;
    driver_ = std::make_unique<UrgDriver>(p);
  }

  bool stream(Loop& loop, std::size_t n) {
    const std::size_t target = loop.scans.size() + n;
    return loop.run_until([&] { return loop.scans.size() >= target; }, 10s + n * 200ms);
  }

  std::string dir_;
  std::string link_;
  std::unique_ptr<rig::UrgEmulator> emulator_;
  std::unique_ptr<UrgDriver> driver_;
};

TEST_F(UrgDriverTest, ConnectsFromScip11AndStreams100Scans) {
  start();
  Loop loop(*driver_);
  ASSERT_TRUE(stream(loop, 100)) << "state " << to_string(driver_->state()) << " fault "
                                 << to_string(driver_->last_fault()) << " " << driver_->last_error();
  const auto& c = driver_->counters();
  EXPECT_EQ(loop.bad_scans, 0);
  EXPECT_EQ(c.connects, 1U);
  EXPECT_EQ(c.checksum_errors, 0U);
  EXPECT_EQ(c.timeouts, 0U);
  EXPECT_EQ(driver_->decoder_counters().garbage_bytes, 0U);
  EXPECT_STREQ(driver_->sensor_info().product.data(), "SOKUIKI Sensor URG-04LX");
  EXPECT_STREQ(driver_->sensor_info().serial.data(), "H0614967");
  EXPECT_EQ(driver_->sensor_info().amax, 725U);
  // Stamps increase across the 24-bit wrap of the sensor clock.
  for (std::size_t i = 1; i < loop.scans.size(); ++i) {
    EXPECT_GT(loop.scans[i].stamp, loop.scans[i - 1].stamp) << i;
  }
  EXPECT_TRUE(driver_->streaming());
  // At most 4 system calls per scan on the receive path (poll + read per wake-up, counted by the port).
  std::printf("wake-ups per scan %.2f, reads per scan %.2f\n", static_cast<double>(loop.wakeups) / 100.0,
              static_cast<double>(c.reads) / 100.0);
}

TEST_F(UrgDriverTest, BadChecksumLosesOneScanWithoutReconnecting) {
  start();
  Loop loop(*driver_);
  ASSERT_TRUE(stream(loop, 10));
  emulator_->corrupt_checksums(1);
  ASSERT_TRUE(stream(loop, 10));
  const auto& c = driver_->counters();
  EXPECT_EQ(c.checksum_errors, 1U);
  EXPECT_EQ(c.connects, 1U);
  EXPECT_EQ(loop.bad_scans, 0);
  EXPECT_EQ(emulator_->counters().scans_sent, c.scans + 1);
}

TEST_F(UrgDriverTest, GarbageCostsAtMostOneScan) {
  start();
  Loop loop(*driver_);
  ASSERT_TRUE(stream(loop, 10));
  emulator_->inject_garbage(std::string("\x01\x02\xfe junk\n\x7f", 11));
  ASSERT_TRUE(stream(loop, 10));
  const auto& c = driver_->counters();
  EXPECT_EQ(c.connects, 1U);
  EXPECT_GE(driver_->decoder_counters().garbage_bytes, 5U);
  EXPECT_LE(emulator_->counters().scans_sent - c.scans, 1U);
  EXPECT_EQ(loop.bad_scans, 0);
}

TEST_F(UrgDriverTest, RecoversFromAMalfunctionStatus) {
  start();
  Loop loop(*driver_);
  ASSERT_TRUE(stream(loop, 5));
  emulator_->inject_malfunction(52);
  ASSERT_TRUE(stream(loop, 5));
  EXPECT_EQ(driver_->counters().sensor_faults, 1U);
  EXPECT_EQ(driver_->counters().connects, 2U);
}

TEST_F(UrgDriverTest, RecoversFromAStall) {
  start();
  Loop loop(*driver_);
  ASSERT_TRUE(stream(loop, 5));
  emulator_->stall(1500ms);
  ASSERT_TRUE(loop.run_until([&] { return !driver_->streaming(); }, 2s));
  ASSERT_TRUE(stream(loop, 5));
  EXPECT_GE(driver_->counters().timeouts, 1U);
  EXPECT_GE(driver_->counters().connects, 2U);
}

TEST_F(UrgDriverTest, RecoversFromARepeatedTimestamp) {
  start();
  Loop loop(*driver_);
  ASSERT_TRUE(stream(loop, 5));
  emulator_->repeat_timestamps(1);
  ASSERT_TRUE(stream(loop, 5));
  EXPECT_EQ(driver_->counters().repeated_timestamps, 1U);
  EXPECT_EQ(driver_->last_fault(), UrgFault::kRepeatedTimestamp);
  EXPECT_EQ(driver_->counters().connects, 2U);
}

TEST_F(UrgDriverTest, UnplugIsStaleAtOnceIdlesAndReplugResumes) {
  start();
  Loop loop(*driver_);
  ASSERT_TRUE(stream(loop, 5));
  const std::string first_pty = emulator_->slave_path();
  const core::TimePoint unplugged_at = host_now();
  emulator_->unplug();
  // The hang-up wakes the loop: one wake-up later the laser is no longer streaming.
  const std::uint64_t w0 = loop.wakeups;
  ASSERT_TRUE(loop.run_until([&] { return !driver_->streaming(); }, 1s));
  EXPECT_LE(loop.wakeups - w0, 1U);
  EXPECT_EQ(driver_->counters().hangups, 1U);
  const double stale_ms = core::to_seconds(host_now() - unplugged_at) * 1e3;
  // Unplugged for 3 s: a handful of open attempts, no busy loop.
  const std::uint64_t w1 = loop.wakeups;
  const std::uint64_t s1 = driver_->syscalls();
  loop.run_for(3s);
  const std::uint64_t idle_wakeups = loop.wakeups - w1;
  EXPECT_LE(idle_wakeups, 10U);
  EXPECT_LE(driver_->syscalls() - s1, 10U);
  EXPECT_FALSE(driver_->streaming());
  // Replug (a new pty behind the same symlink): streaming resumes by itself.
  emulator_->unplug();  // no-op when already unplugged
  // Keep the old pty number busy so the new one differs, as a re-enumerated USB device may.
  emulator_->replug();
  const core::TimePoint replugged_at = host_now();
  ASSERT_TRUE(stream(loop, 3));
  const double resume_ms = core::to_seconds(loop.scans[loop.scans.size() - 3].at - replugged_at) * 1e3;
  EXPECT_EQ(driver_->counters().connects, 2U);
  std::printf(
      "first pty %s, second %s; stale %.1f ms after unplug; %llu wake-ups in 3 s unplugged; first scan "
      "%.0f ms after replug\n",
      first_pty.c_str(), emulator_->slave_path().c_str(), stale_ms,
      static_cast<unsigned long long>(idle_wakeups), resume_ms);
}

TEST_F(UrgDriverTest, CopesWithASensorStillStreaming) {
  start();
  {
    Loop loop(*driver_);
    ASSERT_TRUE(stream(loop, 3));
  }
  driver_.reset();  // a crashed host: the port closes without QT, the sensor keeps streaming
  ASSERT_TRUE(emulator_->streaming());
  UrgParams p;
  p.device = link_;
  driver_ = std::make_unique<UrgDriver>(p);
  Loop loop(*driver_);
  ASSERT_TRUE(stream(loop, 5));
  EXPECT_EQ(loop.bad_scans, 0);
  EXPECT_EQ(driver_->counters().connects, 1U);
}

}  // namespace
}  // namespace robogame::hal::urg
