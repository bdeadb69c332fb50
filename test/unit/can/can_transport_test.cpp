#include <gtest/gtest.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <linux/can/error.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include "hal/can/can_transport.hpp"
#include "test/support/alloc_counter.hpp"

namespace robogame::hal::can {
namespace {

using protocol::CanFrame;

core::TimePoint at_ms(std::int64_t ms) {
  return core::time_from_ns(ms * 1'000'000);
}

CanFrame make(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  std::size_t i = 0;
  for (auto b : bytes) {
    f.data[i++] = b;
  }
  return f;
}

std::string temp_path(const char* name) {
  return ::testing::TempDir() + "robogame_can_" + std::to_string(::getpid()) + "_" + name;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Both ends of a socketpair as transports: the rig's bus and the master.
struct Pair {
  std::unique_ptr<CanTransport> master;
  std::unique_ptr<CanTransport> bus;
};

Pair make_pair(const CanParams& master_params, std::vector<CanFilter> filters = {}) {
  int fds[2];
  EXPECT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds), 0);
  std::string error;
  Pair p;
  p.master = CanTransport::adopt(fds[0], master_params, filters, error);
  EXPECT_TRUE(p.master) << error;
  p.bus = CanTransport::adopt(fds[1], CanParams{}, {}, error);
  EXPECT_TRUE(p.bus) << error;
  return p;
}

TEST(CanTransport, FramesCrossWithTheirBoundariesKept) {
  Pair p = make_pair(CanParams{});
  ASSERT_EQ(p.bus->write(at_ms(1), make(0x181, {0x37, 0x02, 0x10, 0x27, 0, 0})), IoStatus::kOk);
  ASSERT_EQ(p.bus->write(at_ms(1), make(0x701, {0x05})), IoStatus::kOk);
  ASSERT_EQ(p.bus->write(at_ms(1), make(0x080, {})), IoStatus::kOk);

  core::FixedVector<CanFrame, 8> got;
  ASSERT_EQ(p.master->read(at_ms(2), got), IoStatus::kOk);
  ASSERT_EQ(got.size(), 3U);
  EXPECT_EQ(got[0], make(0x181, {0x37, 0x02, 0x10, 0x27, 0, 0}));
  EXPECT_EQ(got[1], make(0x701, {0x05}));
  EXPECT_EQ(got[2], make(0x080, {}));
  EXPECT_EQ(p.master->counters().rx_frames, 3U);

  got.clear();
  EXPECT_EQ(p.master->read(at_ms(3), got), IoStatus::kOk);  // nothing pending is not an error
  EXPECT_TRUE(got.empty());
}

TEST(CanTransport, FiltersDropOtherIds) {
  Pair p = make_pair(CanParams{}, {{0x181, 0x7FF}, {0x700, 0x780}});
  ASSERT_EQ(p.bus->write(at_ms(1), make(0x181, {1, 2, 3, 4, 5, 6})), IoStatus::kOk);
  ASSERT_EQ(p.bus->write(at_ms(1), make(0x182, {1, 2, 3, 4, 5, 6})), IoStatus::kOk);  // another node
  ASSERT_EQ(p.bus->write(at_ms(1), make(0x77F, {0x05})), IoStatus::kOk);              // any heartbeat
  core::FixedVector<CanFrame, 8> got;
  ASSERT_EQ(p.master->read(at_ms(2), got), IoStatus::kOk);
  ASSERT_EQ(got.size(), 2U);
  EXPECT_EQ(got[0].id, 0x181U);
  EXPECT_EQ(got[1].id, 0x77FU);
  EXPECT_EQ(p.master->counters().rx_filtered, 1U);
}

TEST(CanTransport, ReadStopsAtTheCallersCapacityAndKeepsTheRest) {
  Pair p = make_pair(CanParams{});
  for (std::uint8_t i = 0; i < 5; ++i) {
    ASSERT_EQ(p.bus->write(at_ms(1), make(0x700 + 1U + i, {0x05})), IoStatus::kOk);
  }
  core::FixedVector<CanFrame, 3> got;
  ASSERT_EQ(p.master->read(at_ms(2), got), IoStatus::kOk);
  EXPECT_EQ(got.size(), 3U);
  got.clear();
  ASSERT_EQ(p.master->read(at_ms(3), got), IoStatus::kOk);
  ASSERT_EQ(got.size(), 2U);
  EXPECT_EQ(got[1].id, 0x705U);
}

struct can_frame error_frame(std::uint32_t cls, std::uint8_t ctrl = 0) {
  struct can_frame f {};
  f.can_id = CAN_ERR_FLAG | cls;
  f.len = CAN_ERR_DLC;
  f.data[1] = ctrl;
  return f;
}

TEST(CanTransport, ErrorFramesDriveTheBusState) {
  Pair p = make_pair(CanParams{});
  core::FixedVector<CanFrame, 8> got;
  ASSERT_EQ(p.bus->write_raw(at_ms(1), error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE)), IoStatus::kOk);
  ASSERT_EQ(p.master->read(at_ms(1), got), IoStatus::kOk);
  EXPECT_EQ(p.master->bus_state(), BusState::kErrorPassive);
  ASSERT_EQ(p.bus->write_raw(at_ms(2), error_frame(CAN_ERR_BUSOFF)), IoStatus::kOk);
  ASSERT_EQ(p.master->read(at_ms(2), got), IoStatus::kOk);
  EXPECT_EQ(p.master->bus_state(), BusState::kBusOff);
  // "Back to error active" does not end a bus-off; only the controller's restart does.
  ASSERT_EQ(p.bus->write_raw(at_ms(3), error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE)), IoStatus::kOk);
  ASSERT_EQ(p.master->read(at_ms(3), got), IoStatus::kOk);
  EXPECT_EQ(p.master->bus_state(), BusState::kBusOff);
  ASSERT_EQ(p.bus->write_raw(at_ms(4), error_frame(CAN_ERR_RESTARTED)), IoStatus::kOk);
  ASSERT_EQ(p.master->read(at_ms(4), got), IoStatus::kOk);
  EXPECT_EQ(p.master->bus_state(), BusState::kErrorActive);
  EXPECT_TRUE(got.empty());  // error frames never reach the caller as data
  const CanCounters c = p.master->counters();
  EXPECT_EQ(c.rx_error_frames, 4U);
  EXPECT_EQ(c.bus_off_events, 1U);
  EXPECT_EQ(c.error_passive_events, 1U);
  EXPECT_EQ(c.restarts, 1U);
}

TEST(CanTransport, ExtendedAndRemoteFramesAreCountedNotDelivered) {
  Pair p = make_pair(CanParams{});
  struct can_frame eff {};
  eff.can_id = CAN_EFF_FLAG | 0x18FF0001;
  eff.len = 1;
  struct can_frame rtr {};
  rtr.can_id = CAN_RTR_FLAG | 0x701;
  ASSERT_EQ(p.bus->write_raw(at_ms(1), eff), IoStatus::kOk);
  ASSERT_EQ(p.bus->write_raw(at_ms(1), rtr), IoStatus::kOk);
  core::FixedVector<CanFrame, 8> got;
  ASSERT_EQ(p.master->read(at_ms(1), got), IoStatus::kOk);
  EXPECT_TRUE(got.empty());
  EXPECT_EQ(p.master->counters().rx_unsupported, 2U);
}

TEST(CanTransport, RefusesFramesThatDoNotFitClassicCan) {
  Pair p = make_pair(CanParams{});
  CanFrame bad = make(0x800, {1});
  EXPECT_EQ(p.master->write(at_ms(1), bad), IoStatus::kError);
  bad = make(0x123, {1});
  bad.dlc = 9;
  EXPECT_EQ(p.master->write(at_ms(1), bad), IoStatus::kError);
  EXPECT_EQ(p.master->counters().tx_errors, 2U);
  EXPECT_EQ(p.master->counters().tx_frames, 0U);
}

TEST(CanTransport, ReportsAClosedPeer) {
  Pair p = make_pair(CanParams{});
  p.bus.reset();
  core::FixedVector<CanFrame, 8> got;
  EXPECT_EQ(p.master->read(at_ms(1), got), IoStatus::kClosed);
  EXPECT_EQ(p.master->write(at_ms(1), make(0x080, {})), IoStatus::kClosed);
}

TEST(CanTransport, ReadAndWriteDoNotAllocate) {
  Pair p = make_pair(CanParams{});
  core::FixedVector<CanFrame, 8> got;
  test::AllocationScope scope;
  for (int i = 0; i < 100; ++i) {
    ASSERT_EQ(p.bus->write(at_ms(i), make(0x181, {1, 2, 3, 4, 5, 6})), IoStatus::kOk);
    ASSERT_EQ(p.master->read(at_ms(i), got), IoStatus::kOk);
    got.clear();
  }
  EXPECT_EQ(scope.allocations(), 0U);
}

TEST(CanTransport, MirrorsBothDirectionsToACandumpLog) {
  CanParams params;
  params.interface = "unix:/nowhere";  // only names the log's interface here
  params.log_path = temp_path("mirror.log");
  Pair p = make_pair(params);
  ASSERT_EQ(p.master->write(core::time_from_ns(1'000'000'000 + 20'000),
                            make(0x201, {0x0F, 0x00, 0xDC, 0x05, 0, 0})),
            IoStatus::kOk);
  ASSERT_EQ(p.master->write(core::time_from_ns(1'000'030'000), make(0x080, {})), IoStatus::kOk);
  ASSERT_EQ(p.bus->write(at_ms(1001), make(0x181, {0x37, 0x06, 0xE8, 0x03, 0, 0})), IoStatus::kOk);
  ASSERT_EQ(p.bus->write_raw(at_ms(1002), error_frame(CAN_ERR_BUSOFF)), IoStatus::kOk);
  core::FixedVector<CanFrame, 8> got;
  ASSERT_EQ(p.master->read(core::time_from_ns(1'002'000'000), got), IoStatus::kOk);
  ASSERT_TRUE(p.master->flush_log());
  EXPECT_EQ(slurp(params.log_path),
            "(1.000020) can0 201#0F00DC050000\n"
            "(1.000030) can0 080#\n"
            "(1.002000) can0 181#3706E8030000\n"
            "(1.002000) can0 20000040#0000000000000000\n");
  std::remove(params.log_path.c_str());
}

TEST(CanTransport, ALogThatCannotBeOpenedIsAClearError) {
  CanParams params;
  params.log_path = "/nonexistent-dir/can.log";
  int fds[2];
  ASSERT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds), 0);
  std::string error;
  EXPECT_FALSE(CanTransport::adopt(fds[0], params, {}, error));
  EXPECT_NE(error.find("/nonexistent-dir/can.log"), std::string::npos) << error;
  ::close(fds[1]);
}

TEST(CanTransport, OpensUnixPathsOfTheRig) {
  const std::string path = temp_path("bus.sock");
  ::unlink(path.c_str());
  const int listener = ::socket(AF_UNIX, SOCK_SEQPACKET, 0);
  ASSERT_GE(listener, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", path.c_str());
  ASSERT_EQ(::bind(listener, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  ASSERT_EQ(::listen(listener, 1), 0);

  CanParams params;
  params.interface = "unix:" + path;
  std::string error;
  auto master = CanTransport::open(params, {}, error);
  ASSERT_TRUE(master) << error;
  const int accepted = ::accept(listener, nullptr, nullptr);
  ASSERT_GE(accepted, 0);
  auto bus = CanTransport::adopt(accepted, CanParams{}, {}, error);
  ASSERT_TRUE(bus) << error;
  ASSERT_EQ(master->write(at_ms(1), make(0x000, {0x01, 0x00})), IoStatus::kOk);
  core::FixedVector<CanFrame, 4> got;
  ASSERT_EQ(bus->read(at_ms(1), got), IoStatus::kOk);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0], make(0x000, {0x01, 0x00}));
  ::close(listener);
  ::unlink(path.c_str());
}

TEST(CanTransport, UnixPathWithoutARigIsAClearError) {
  CanParams params;
  params.interface = "unix:" + temp_path("nobody-listens.sock");
  std::string error;
  EXPECT_FALSE(CanTransport::open(params, {}, error));
  EXPECT_NE(error.find("nobody-listens.sock"), std::string::npos) << error;
  EXPECT_NE(error.find("connect"), std::string::npos) << error;
}

TEST(CanTransport, SocketCanFailsWithAClearError) {
  // This machine's kernel has no AF_CAN (errno 97); one with SocketCAN still has no interface of this name.
  CanParams params;
  params.interface = "rgnocan0";
  std::string error;
  const std::array<CanFilter, 1> filters{{{0x181, 0x7FF}}};
  EXPECT_FALSE(CanTransport::open(params, filters, error));
  EXPECT_NE(error.find("rgnocan0"), std::string::npos) << error;
  const int probe = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (probe < 0 && errno == EAFNOSUPPORT) {
    EXPECT_NE(error.find("errno 97"), std::string::npos) << error;
    EXPECT_NE(error.find("unix:"), std::string::npos) << error;
  } else {
    if (probe >= 0) {
      ::close(probe);
    }
    EXPECT_NE(error.find("no such network interface"), std::string::npos) << error;
  }
}

}  // namespace
}  // namespace robogame::hal::can
