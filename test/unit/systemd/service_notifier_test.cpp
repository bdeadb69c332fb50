#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "app/robogame/builtin_world.hpp"
#include "app/robogame/service_loop.hpp"
#include "hal/systemd/service_notifier.hpp"

namespace robogame::hal {
namespace {

// Plays systemd's side: a datagram socket bound at a temporary path that collects what the service sends.
class FakeSystemd {
 public:
  FakeSystemd() {
    char dir_template[] = "/tmp/robogame-notify-XXXXXX";
    dir_ = mkdtemp(dir_template);
    path_ = dir_ + "/notify";
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", path_.c_str());
    EXPECT_EQ(bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0);
  }
  ~FakeSystemd() {
    close(fd_);
    unlink(path_.c_str());
    rmdir(dir_.c_str());
  }
  const std::string& path() const { return path_; }
  std::vector<std::string> received() {
    std::vector<std::string> out;
    char buf[256];
    for (;;) {
      const ssize_t n = recv(fd_, buf, sizeof buf, 0);
      if (n < 0) {
        return out;
      }
      out.emplace_back(buf, static_cast<std::size_t>(n));
    }
  }

 private:
  std::string dir_;
  std::string path_;
  int fd_ = -1;
};

TEST(ServiceNotifier, SendsProtocolMessages) {
  FakeSystemd systemd;
  ServiceNotifier n;
  std::string error;
  ASSERT_TRUE(n.open(systemd.path(), std::chrono::seconds(2), error)) << error;
  EXPECT_TRUE(n.enabled());
  EXPECT_EQ(n.watchdog_ping_interval(), std::chrono::seconds(1));
  EXPECT_TRUE(n.notify_ready());
  EXPECT_TRUE(n.ping_watchdog());
  EXPECT_TRUE(n.notify_stopping());
  EXPECT_EQ(systemd.received(), (std::vector<std::string>{"READY=1", "WATCHDOG=1", "STOPPING=1"}));
}

TEST(ServiceNotifier, WithoutSocketEverySendIsANoOp) {
  ServiceNotifier n;
  std::string error;
  ASSERT_TRUE(n.open("", core::Duration::zero(), error));
  EXPECT_FALSE(n.enabled());
  EXPECT_TRUE(n.notify_ready());
}

TEST(ServiceNotifier, UnusableSocketIsAClearError) {
  ServiceNotifier n;
  std::string error;
  EXPECT_FALSE(n.open("/nonexistent/dir/notify", std::chrono::seconds(1), error));
  EXPECT_NE(error.find("cannot connect to NOTIFY_SOCKET /nonexistent/dir/notify"), std::string::npos)
      << error;
  EXPECT_FALSE(n.open("relative/path", std::chrono::seconds(1), error));
  EXPECT_NE(error.find("not a usable socket path"), std::string::npos) << error;
}

TEST(ServiceNotifier, WatchdogPidOfAnotherProcessDisablesTheWatchdog) {
  FakeSystemd systemd;
  setenv("NOTIFY_SOCKET", systemd.path().c_str(), 1);
  setenv("WATCHDOG_USEC", "4000000", 1);
  setenv("WATCHDOG_PID", std::to_string(getpid() + 1).c_str(), 1);
  ServiceNotifier other;
  std::string error;
  ASSERT_TRUE(other.open_from_environment(error)) << error;
  EXPECT_EQ(other.watchdog_ping_interval(), core::Duration::zero());
  setenv("WATCHDOG_PID", std::to_string(getpid()).c_str(), 1);
  ServiceNotifier ours;
  ASSERT_TRUE(ours.open_from_environment(error)) << error;
  EXPECT_EQ(ours.watchdog_ping_interval(), std::chrono::seconds(2));
  unsetenv("NOTIFY_SOCKET");
  unsetenv("WATCHDOG_USEC");
  unsetenv("WATCHDOG_PID");
}

TEST(ServiceNotifier, LoopPingsAtHalfTheWatchdogPeriod) {
  FakeSystemd systemd;
  ServiceNotifier n;
  std::string error;
  ASSERT_TRUE(n.open(systemd.path(), std::chrono::milliseconds(200), error)) << error;
  app::BuiltinWorld world;
  app::ServiceLoop loop({50.0, 60.0}, controller::ControllerParams{}, world, {&n, nullptr});
  const core::TimePoint t0 = core::time_from_ns(1'000'000'000);
  for (int i = 0; i < 50; ++i) {  // one second of ticks at 50 Hz, ping every 100 ms
    const core::TimePoint t = t0 + loop.period() * i;
    loop.tick(t, t, 0);
  }
  EXPECT_EQ(loop.watchdog_pings(), 10U);
  EXPECT_EQ(systemd.received().size(), 10U);
}

}  // namespace
}  // namespace robogame::hal
