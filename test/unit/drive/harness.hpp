#pragma once
// The master (DriveBus over a CanTransport) and three emulated drives on the two ends of a socketpair,
// stepped in lock-step on an emulated clock: master read -> master write -> drives step -> time advances one
// tick.

#include <sys/socket.h>

#include <array>
#include <functional>
#include <memory>
#include <string>

#include "app/robogame-rig/emulators/drives/emulated_drive_bus.hpp"
#include "hal/drive/drive_bus.hpp"

namespace robogame::test {

inline constexpr core::Duration kTick = std::chrono::milliseconds(20);

struct DriveRig {
  explicit DriveRig(hal::drive::DriveParams params = {}, rig::EmulatedDriveBusParams emu_params = {},
                    hal::can::CanParams can_params = {})
      : params_(params) {
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds) != 0) {
      error = "socketpair failed";
      return;
    }
    const auto filters = hal::drive::DriveBus::receive_filters(params);
    transport = hal::can::CanTransport::adopt(fds[0], can_params, filters, error);
    emulator = rig::EmulatedDriveBus::adopt(fds[1], emu_params, error);
    if (transport) {
      bus = std::make_unique<hal::drive::DriveBus>(params, *transport);
    }
  }

  bool ok() const { return transport && emulator && bus; }

  // One control tick.
  void tick() {
    bus->read(now);
    bus->write(now, setpoints);
    emulator->step(now);
    now += kTick;
  }

  // Ticks until pred() or `limit` ticks; returns true when pred() became true.
  bool run_until(const std::function<bool()>& pred, int limit = 500) {
    for (int i = 0; i < limit; ++i) {
      if (pred()) {
        return true;
      }
      tick();
    }
    return pred();
  }
  bool bring_up() {
    return run_until([this] { return bus->running(); });
  }

  hal::drive::DriveParams params_;
  std::string error;
  std::unique_ptr<hal::can::CanTransport> transport;
  std::unique_ptr<rig::EmulatedDriveBus> emulator;
  std::unique_ptr<hal::drive::DriveBus> bus;
  core::TimePoint now = core::time_from_ns(1'000'000'000);
  std::array<double, 3> setpoints{};
};

}  // namespace robogame::test
