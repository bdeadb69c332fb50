// Fuzzes DriveBus's CAN frame handling (hal/drive): the master on one end of a socketpair, on the other the
// rig's three emulated CiA 402 drives and the fuzzer's own frames. Input: one header byte, then records:
//   0x00..0x7F  a frame for the master: id (2 bytes: 11-bit id, top 3 bits the EFF/RTR/ERR flags), length
//               byte (any value: above 8 is malformed), 8 data bytes;
//   0x80..0xFF  (byte & 0x0F) + 1 control ticks of 20 ms; bit 6 set: the emulated drives are silent then.
// Header: bit 0 brings the drives up with the emulator first (the frames then hit a running bus), bits 1-3
// pick the setpoints (zero, moderate, beyond the limit, not finite).
// Checked after every tick:
//  - no RPDO1 carries a non-zero target unless the bus is running, the setpoints are finite and every
//    drive is operation enabled; no target exceeds max_motor_rpm;
//  - an EMCY with an error code from one of our drives stops a running bus on that same tick;
//  - running implies every drive enabled and the core's status ok; stopping implies a recorded cause;
//  - counters never go back, error texts stay terminated.

#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <span>
#include <string>

#include <linux/can.h>

#include "app/robogame-rig/emulators/drives/emulated_drive_bus.hpp"
#include "firmware/protocol/cia402/cia301.hpp"
#include "firmware/protocol/cia402/cia402.hpp"
#include "hal/drive/drive_bus.hpp"
#include "test/fuzz/fuzz_check.hpp"

namespace drive = robogame::hal::drive;
namespace cia301 = robogame::protocol::cia301;
namespace cia402 = robogame::protocol::cia402;
using robogame::core::TimePoint;
using robogame::protocol::CanFrame;

namespace {

constexpr auto kTick = std::chrono::milliseconds(20);
constexpr std::size_t kFrameRecord = 11;  // op, id (2), length, data (8) without the op: 11 after it
constexpr int kMaxTicks = 300;            // 6 s of bus time: bounds one input's run time

struct Bench {
  drive::DriveParams params;
  std::unique_ptr<drive::DriveBus> bus;
  std::unique_ptr<robogame::hal::can::CanTransport> transport;
  std::unique_ptr<robogame::rig::EmulatedDriveBus> emulator;
  int inject_fd = -1;  // a second descriptor of the emulator's end: frames written here reach the master
  TimePoint now = robogame::core::time_from_ns(1'000'000'000);
  std::array<double, 3> setpoints{};
  // What the master sent on the current tick, seen by the emulator or drained by hand.
  bool nonzero_target = false;
  bool target_over_limit = false;

  Bench() {
    int fds[2];
    FUZZ_CHECK(::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK, 0, fds) == 0);
    inject_fd = ::dup(fds[1]);
    FUZZ_CHECK(inject_fd >= 0);
    std::string error;
    const auto filters = drive::DriveBus::receive_filters(params);
    transport = robogame::hal::can::CanTransport::adopt(fds[0], {}, filters, error);
    emulator = robogame::rig::EmulatedDriveBus::adopt(fds[1], {}, error);
    FUZZ_CHECK(transport && emulator);
    bus = std::make_unique<drive::DriveBus>(params, *transport);
    emulator->set_frame_observer([this](TimePoint, const CanFrame& f) { look_at_master_frame(f); });
  }
  ~Bench() { ::close(inject_fd); }
  Bench(const Bench&) = delete;
  Bench& operator=(const Bench&) = delete;

  void look_at_master_frame(const CanFrame& f) {
    for (std::uint8_t node : params.node_ids) {
      if (const auto pdo = cia402::decode_rpdo1(node, f)) {
        nonzero_target = nonzero_target || pdo->target_velocity != 0;
        const double limit = params.max_motor_rpm * params.units_per_rpm + 1.0;
        target_over_limit = target_over_limit || std::abs(static_cast<double>(pdo->target_velocity)) > limit;
      }
    }
  }

  // The master's frames when the emulator is silent: read and looked at, so the socket never fills.
  void drain_master_frames() {
    struct can_frame raw {};
    while (::read(inject_fd, &raw, sizeof raw) == static_cast<ssize_t>(sizeof raw)) {
      CanFrame f;
      f.id = raw.can_id & CAN_SFF_MASK;
      f.dlc = raw.len;
      std::memcpy(f.data.data(), raw.data, 8);
      look_at_master_frame(f);
    }
  }

  // Returns whether the frame went onto the bus (a full socket drops it, as a full kernel queue would).
  bool inject(std::uint16_t id_and_flags, std::uint8_t length, std::span<const std::uint8_t, 8> bytes) {
    struct can_frame raw {};
    raw.can_id = id_and_flags & CAN_SFF_MASK;
    if ((id_and_flags & 0x2000U) != 0) {
      raw.can_id |= CAN_EFF_FLAG;
    }
    if ((id_and_flags & 0x4000U) != 0) {
      raw.can_id |= CAN_RTR_FLAG;
    }
    if ((id_and_flags & 0x8000U) != 0) {
      raw.can_id |= CAN_ERR_FLAG;
    }
    raw.len = length;
    std::memcpy(raw.data, bytes.data(), 8);
    return ::write(inject_fd, &raw, sizeof raw) == static_cast<ssize_t>(sizeof raw);
  }

  bool all_enabled() const {
    for (std::size_t i = 0; i < drive::kDrives; ++i) {
      const drive::DriveReport& r = bus->report(i);
      if (r.phase != drive::DrivePhase::kEnabled || r.state != cia402::DriveState::kOperationEnabled) {
        return false;
      }
    }
    return true;
  }

  // One control tick; `emcy_injected` says that an EMCY with an error code of one of our drives was put on
  // the bus since the previous tick.
  void tick(bool drives_silent, bool emcy_injected) {
    const bool was_running = bus->running();
    const drive::DriveCounters before = bus->counters();
    const std::uint64_t overflows = transport->counters().rx_overflow;
    bus->read(now);
    const bool running = bus->running();
    // Only when this read took in every pending frame: beyond max_frames_per_read the EMCY waits in the
    // socket for the next tick, as on the real bus.
    if (emcy_injected && was_running && transport->counters().rx_overflow == overflows) {
      FUZZ_CHECK(!running);
    }
    if (running) {
      FUZZ_CHECK(all_enabled());
      FUZZ_CHECK(bus->status().ok);
    }
    if (bus->phase() == drive::BusPhase::kStopping) {
      FUZZ_CHECK(bus->stop_causes() != drive::kFaultNone);
    }
    nonzero_target = false;
    target_over_limit = false;
    bus->write(now, setpoints);
    if (drives_silent) {
      drain_master_frames();
    } else {
      emulator->step(now);
    }
    const bool finite =
        std::isfinite(setpoints[0]) && std::isfinite(setpoints[1]) && std::isfinite(setpoints[2]);
    if (nonzero_target) {
      FUZZ_CHECK(running && finite);
    }
    FUZZ_CHECK(!target_over_limit);
    const drive::DriveCounters after = bus->counters();
    FUZZ_CHECK(after.faults >= before.faults && after.recoveries >= before.recoveries &&
               after.emcy >= before.emcy);
    FUZZ_CHECK(after.sdo_timeouts >= before.sdo_timeouts && after.tx_failures >= before.tx_failures);
    FUZZ_CHECK(std::strlen(bus->error()) < 200);
    for (std::size_t i = 0; i < drive::kDrives; ++i) {
      FUZZ_CHECK(std::strlen(bus->drive_error(i)) < 200);
    }
    now += kTick;
  }
};

bool is_our_emcy(const drive::DriveParams& params, std::uint16_t id_and_flags, std::uint8_t length,
                 std::span<const std::uint8_t, 8> bytes) {
  if ((id_and_flags & 0xE000U) != 0 || length != 8 || (bytes[0] == 0 && bytes[1] == 0)) {
    return false;
  }
  for (std::uint8_t node : params.node_ids) {
    if ((id_and_flags & CAN_SFF_MASK) == cia301::kEmcyBase + node) {
      return true;
    }
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) {
    return 0;
  }
  Bench bench;
  const std::uint8_t header = data[0];
  constexpr std::array<double, 5> kSetpoints = {0.0, 1000.0, -2500.0, 5000.0,
                                                std::numeric_limits<double>::quiet_NaN()};
  const std::size_t pick = ((header >> 1U) & 7U) % kSetpoints.size();
  bench.setpoints = {kSetpoints[pick], -kSetpoints[pick] / 2.0, kSetpoints[pick] / 3.0};
  int ticks = 0;
  if ((header & 1U) != 0) {
    while (!bench.bus->running() && ticks < 500) {
      bench.tick(false, false);
      ++ticks;
    }
  }
  std::span<const std::uint8_t> rest(data + 1, size - 1);
  bool emcy_pending = false;
  while (!rest.empty() && ticks < kMaxTicks) {
    const std::uint8_t op = rest[0];
    rest = rest.subspan(1);
    if (op >= 0x80U) {
      const int n = (op & 0x0F) + 1;
      for (int i = 0; i < n && ticks < kMaxTicks; ++i, ++ticks) {
        bench.tick((op & 0x40U) != 0, emcy_pending);
        emcy_pending = false;
      }
      continue;
    }
    if (rest.size() < kFrameRecord) {
      break;
    }
    const auto id = static_cast<std::uint16_t>(rest[0] | (rest[1] << 8U));
    const std::uint8_t length = rest[2];
    const std::span<const std::uint8_t, 8> bytes = rest.subspan(3).first<8>();
    const bool sent = bench.inject(id, length, bytes);
    emcy_pending = emcy_pending || (sent && is_our_emcy(bench.params, id, length, bytes));
    rest = rest.subspan(kFrameRecord);
  }
  bench.tick(false, emcy_pending);
  return 0;
}
