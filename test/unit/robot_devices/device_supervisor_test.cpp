// DeviceSupervisor with fake devices and a synthetic clock: a configure that fails and succeeds after the
// back-off, a device that vanishes while active (absent on that very tick, so the real core stops), one
// helper thread for every configure, the loop's calls allocation-free, and the orderly stop in order.
#include <gtest/gtest.h>

#include <dirent.h>

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "app/robogame/device_supervisor.hpp"
#include "firmware/controller/controller.hpp"
#include "test/support/alloc_counter.hpp"

namespace robogame::app {
namespace {

constexpr core::Duration kTick = std::chrono::milliseconds(20);
constexpr core::Duration kReopenMin = std::chrono::milliseconds(100);
constexpr core::Duration kReopenMax = std::chrono::milliseconds(400);
// The supervisor's indices: the fixture adds the devices in this order.
constexpr std::size_t kDrivesAt = 0;
constexpr std::size_t kCupAt = 1;

// Where the test's devices record what happened to them, in order.
struct Journal {
  std::mutex mutex;
  std::vector<std::string> events;
  std::set<std::thread::id> configure_threads;
  void add(const std::string& e) {
    const std::lock_guard<std::mutex> lock(mutex);
    events.push_back(e);
  }
};

// A device that fills one status of the core's inputs. Its script is set by the test between ticks
// (atomics: configure reads them on the helper).
class FakeDevice final : public LifecycleDevice {
 public:
  FakeDevice(const char* name, core::DeviceStatus controller::Inputs::*status, Journal& journal)
      : name_(name), status_(status), journal_(journal) {}

  const char* name() const override { return name_; }
  bool configure(core::TimePoint now, bool /*log_failure*/) override {
    {
      const std::lock_guard<std::mutex> lock(journal_.mutex);
      journal_.configure_threads.insert(std::this_thread::get_id());
    }
    configure_times.push_back(now);  // only the helper (or start()) touches it, one job at a time
    if (configure_failures_left.load() > 0) {
      --configure_failures_left;
      return false;
    }
    present = true;
    return true;
  }
  void cleanup() override { ++cleanups; }
  bool activate(core::TimePoint /*now*/) override { return true; }
  DeviceReturn read(core::TimePoint now, controller::Inputs& in) override {
    if (!present.load()) {
      return DeviceReturn::kLost;  // deliberately leaves `in` alone: the supervisor must fill it
    }
    in.*status_ = {true, now};
    return DeviceReturn::kOk;
  }
  DeviceReturn write(core::TimePoint /*now*/, const controller::Outputs& /*out*/) override {
    return DeviceReturn::kOk;
  }
  bool deactivate(core::TimePoint /*now*/) override {
    journal_.add(std::string("deactivate ") + name_);
    return --deactivate_steps_left <= 0;
  }
  void fill_absent(controller::Inputs& in) const override { in.*status_ = {false, {}}; }

  std::atomic<int> configure_failures_left{0};
  std::atomic<bool> present{true};
  std::atomic<int> cleanups{0};
  int deactivate_steps_left = 1;
  std::vector<core::TimePoint> configure_times;

 private:
  const char* name_;
  core::DeviceStatus controller::Inputs::*status_;
  Journal& journal_;
};

std::size_t thread_count() {
  std::size_t n = 0;
  DIR* dir = ::opendir("/proc/self/task");
  if (dir == nullptr) {
    return 0;
  }
  while (const dirent* e = ::readdir(dir)) {
    n += e->d_name[0] != '.' ? 1U : 0U;
  }
  ::closedir(dir);
  return n;
}

class DeviceSupervisorTest : public ::testing::Test {
 protected:
  DeviceSupervisorTest()
      : laser_("laser", &controller::Inputs::laser, journal_),
        drives_("drives", &controller::Inputs::drives, journal_),
        cup_("cup", &controller::Inputs::cup, journal_) {
    supervisor_ = std::make_unique<DeviceSupervisor>(SupervisorParams{kReopenMin, kReopenMax});
    EXPECT_TRUE(supervisor_->add(drives_));
    EXPECT_TRUE(supervisor_->add(cup_));
    EXPECT_TRUE(supervisor_->add(laser_));
    out_.stop_reasons = controller::kStopNotStarted;  // until the first tick has run the core
  }

  // One tick: the supervisor's read, the real core, the supervisor's write (with the core's outputs).
  void tick() {
    ASSERT_TRUE(supervisor_->wait_until_settled(std::chrono::seconds(10)));
    // in_ is kept from the tick before, as the loop keeps its Inputs: a lost device whose inputs were not
    // filled as absent would still read as ok with last tick's stamp.
    in_.now = now_;
    const std::size_t news = test::thread_allocation_count();
    const std::size_t deletes = test::thread_deallocation_count();
    supervisor_->read(now_, in_);
    core_.step(in_, out_);
    supervisor_->write(now_, out_);
    loop_allocations_ += test::thread_allocation_count() - news;
    loop_frees_ += test::thread_deallocation_count() - deletes;
    now_ += kTick;
  }
  int ticks_until(const std::function<bool()>& pred, int limit = 200) {
    for (int i = 0; i < limit; ++i) {
      if (pred()) {
        return i;
      }
      tick();
    }
    return pred() ? limit : -1;
  }

  Journal journal_;
  FakeDevice laser_;
  FakeDevice drives_;
  FakeDevice cup_;
  std::unique_ptr<DeviceSupervisor> supervisor_;
  controller::Controller core_{controller::ControllerParams{}};
  controller::Inputs in_;
  controller::Outputs out_;
  core::TimePoint now_ = core::time_from_ns(5'000'000'000);
  std::size_t loop_allocations_ = 0;
  std::size_t loop_frees_ = 0;
};

TEST_F(DeviceSupervisorTest, AllPresentAreActiveAtStartAndTheCoreRuns) {
  EXPECT_TRUE(supervisor_->start(now_));
  tick();
  tick();
  for (std::size_t i = 0; i < supervisor_->count(); ++i) {
    EXPECT_EQ(supervisor_->state(i), DeviceState::kOk) << i;
    EXPECT_EQ(supervisor_->activations(i), 1U) << i;
  }
  EXPECT_EQ(out_.stop_reasons, controller::kStopNone);
  EXPECT_EQ(supervisor_->jobs_run(), 0U) << "start() configured on the caller's thread";
}

TEST_F(DeviceSupervisorTest, AFailedConfigureIsRetriedAfterADoublingBackoffThenActivates) {
  drives_.configure_failures_left = 3;
  EXPECT_FALSE(supervisor_->start(now_));
  const core::TimePoint started = now_;
  EXPECT_EQ(supervisor_->state(kDrivesAt), DeviceState::kMissing);
  tick();
  EXPECT_FALSE(in_.drives.ok);
  EXPECT_NE(out_.stop_reasons & controller::kStopDrivesStale, 0U) << "a missing device stops the robot";

  ASSERT_GE(ticks_until([&] { return supervisor_->state(kDrivesAt) == DeviceState::kOk; }), 0);
  ASSERT_EQ(drives_.configure_times.size(), 4U);  // start, then three retries
  // Waits of 100, 200, 400 ms (capped at reopen_max), each measured from the failure before.
  const core::Duration expected[] = {kReopenMin, 2 * kReopenMin, kReopenMax};
  for (std::size_t k = 1; k < 4; ++k) {
    const core::Duration wait = drives_.configure_times[k] - drives_.configure_times[k - 1];
    EXPECT_GE(wait, expected[k - 1]) << "retry " << k;
    EXPECT_LT(wait, expected[k - 1] + 3 * kTick) << "retry " << k;
  }
  EXPECT_EQ(supervisor_->activations(kDrivesAt), 1U);
  tick();
  EXPECT_TRUE(in_.drives.ok);
  EXPECT_GT(now_ - started, kReopenMin + 2 * kReopenMin + kReopenMax);
  // The other two were not held back by it.
  EXPECT_EQ(laser_.configure_times.size(), 1U);
  EXPECT_EQ(cup_.configure_times.size(), 1U);
}

TEST_F(DeviceSupervisorTest, ADeviceThatVanishesIsAbsentOnThatTickAndTheCoreStops) {
  ASSERT_TRUE(supervisor_->start(now_));
  ASSERT_GE(ticks_until([&] { return out_.stop_reasons == controller::kStopNone; }), 0);
  ASSERT_TRUE(in_.cup.ok);
  const int cleanups = cup_.cleanups.load();  // each configure starts with one

  cup_.present = false;
  tick();
  EXPECT_FALSE(in_.cup.ok) << "the supervisor filled the lost device's inputs as absent";
  EXPECT_NE(out_.stop_reasons & controller::kStopCupStale, 0U);
  EXPECT_EQ(out_.command.vx, 0.0);
  EXPECT_EQ(out_.command.vy, 0.0);
  EXPECT_EQ(out_.command.omega, 0.0);
  EXPECT_EQ(supervisor_->state(kCupAt), DeviceState::kMissing);
  EXPECT_EQ(supervisor_->losses(kCupAt), 1U);
  EXPECT_EQ(cup_.cleanups.load(), cleanups) << "cleaned up on the helper, before the next configure";

  // Back: reconfigured after reopen_min (the leftovers cleaned up first), active again, the core runs.
  const int ticks = ticks_until([&] { return supervisor_->state(kCupAt) == DeviceState::kOk; });
  ASSERT_GE(ticks, 0);
  EXPECT_GE(ticks * kTick, kReopenMin);
  EXPECT_EQ(cup_.cleanups.load(), cleanups + 1);
  EXPECT_EQ(supervisor_->activations(kCupAt), 2U);
  ASSERT_GE(ticks_until([&] { return out_.stop_reasons == controller::kStopNone; }), 0);
}

TEST_F(DeviceSupervisorTest, OneHelperThreadConfiguresEveryDeviceAndTheLoopNeitherAllocatesNorFrees) {
  drives_.configure_failures_left = 2;
  laser_.configure_failures_left = 1;
  cup_.configure_failures_left = 2;
  const std::size_t threads_before = thread_count();
  EXPECT_FALSE(supervisor_->start(now_));
  EXPECT_EQ(thread_count(), threads_before + 1) << "one helper for all three devices";
  {
    const std::lock_guard<std::mutex> lock(journal_.mutex);
    journal_.configure_threads.clear();  // start() ran the first configures on this thread
  }
  ASSERT_GE(ticks_until([&] { return out_.stop_reasons == controller::kStopNone; }), 0);
  laser_.present = false;
  drives_.present = false;
  tick();
  ASSERT_GE(ticks_until([&] { return out_.stop_reasons == controller::kStopNone; }), 0);

  EXPECT_EQ(supervisor_->jobs_run(), 2U + 1U + 2U + 2U);  // the retries, then laser and drives again
  const std::lock_guard<std::mutex> lock(journal_.mutex);
  ASSERT_EQ(journal_.configure_threads.size(), 1U);
  EXPECT_NE(*journal_.configure_threads.begin(), std::this_thread::get_id());
  EXPECT_EQ(loop_allocations_, 0U);
  EXPECT_EQ(loop_frees_, 0U);
}

TEST_F(DeviceSupervisorTest, TheOrderlyStopDeactivatesEachDeviceInOrderAfterTheOneBefore) {
  drives_.deactivate_steps_left = 3;  // like the drives' ramp and disable: several periods
  ASSERT_TRUE(supervisor_->start(now_));
  tick();
  int steps = 1;
  while (!supervisor_->deactivate_step(now_)) {
    now_ += kTick;
    ++steps;
    ASSERT_LT(steps, 10);
  }
  EXPECT_EQ(steps, 3);
  const std::vector<std::string> expected{"deactivate drives", "deactivate drives", "deactivate drives",
                                          "deactivate cup", "deactivate laser"};
  EXPECT_EQ(journal_.events, expected);
  EXPECT_TRUE(supervisor_->deactivate_step(now_)) << "nothing active any more";
  EXPECT_EQ(journal_.events.size(), expected.size());
  EXPECT_EQ(supervisor_->state(kDrivesAt), DeviceState::kMissing);
}

TEST_F(DeviceSupervisorTest, AMissingDeviceIsNotDeactivatedAndEveryDeviceIsCleanedUpAtTheEnd) {
  laser_.configure_failures_left = 100;
  EXPECT_FALSE(supervisor_->start(now_));
  tick();
  while (!supervisor_->deactivate_step(now_)) {
    now_ += kTick;
  }
  EXPECT_EQ(journal_.events, (std::vector<std::string>{"deactivate drives", "deactivate cup"}));
  ASSERT_TRUE(supervisor_->wait_until_settled(std::chrono::seconds(10)));
  const int before = laser_.cleanups.load() + drives_.cleanups.load() + cup_.cleanups.load();
  supervisor_.reset();
  EXPECT_EQ(laser_.cleanups.load() + drives_.cleanups.load() + cup_.cleanups.load(), before + 3);
}

TEST(DeviceSupervisor, RefusesMoreDevicesThanItHasSlots) {
  Journal journal;
  std::vector<std::unique_ptr<FakeDevice>> devices;
  DeviceSupervisor supervisor(SupervisorParams{});
  for (std::size_t i = 0; i < DeviceSupervisor::kMaxDevices; ++i) {
    devices.push_back(std::make_unique<FakeDevice>("fake", &controller::Inputs::cup, journal));
    EXPECT_TRUE(supervisor.add(*devices.back()));
  }
  FakeDevice extra("extra", &controller::Inputs::cup, journal);
  EXPECT_FALSE(supervisor.add(extra));
  EXPECT_EQ(supervisor.count(), DeviceSupervisor::kMaxDevices);
}

}  // namespace
}  // namespace robogame::app
