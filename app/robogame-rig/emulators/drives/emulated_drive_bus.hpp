#pragma once
// The rig's CAN bus with three emulated CiA 402 drives on it. The master connects with "unix:/path"
// (AF_UNIX SOCK_SEQPACKET, one 16-byte struct can_frame per record) or a test hands in one end of a
// socketpair. step(now) reads what the master sent, lets every drive answer, advances the drives' time and
// sends their frames.
//
// Bus-off knob: set_bus_off(true) sends the master a SocketCAN bus-off error frame and then carries nothing
// in either direction (as a controller off the bus); set_bus_off(false) sends "controller restarted".

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "app/robogame-rig/emulators/drives/emulated_drive.hpp"
#include "hal/can/can_transport.hpp"

namespace robogame::rig {

struct EmulatedDriveBusParams {
  std::array<std::uint8_t, 3> node_ids{1, 2, 3};
  EmulatedDriveParams drive;
};

class EmulatedDriveBus {
 public:
  // Listens on `path` (unlinked first) for the master. Start-up only. Returns nullptr and sets `error` naming
  // the path and the failed call.
  static std::unique_ptr<EmulatedDriveBus> listen(const std::string& path,
                                                  const EmulatedDriveBusParams& params, std::string& error);
  // Serves an already connected SEQPACKET fd (takes ownership). Returns nullptr and sets `error` on failure.
  static std::unique_ptr<EmulatedDriveBus> adopt(int fd, const EmulatedDriveBusParams& params,
                                                 std::string& error);
  ~EmulatedDriveBus();
  EmulatedDriveBus(const EmulatedDriveBus&) = delete;
  EmulatedDriveBus& operator=(const EmulatedDriveBus&) = delete;

  // One step of emulated time: accept a waiting master, deliver its frames, step the drives, send their
  // frames. Returns false when the master has gone (closed connection) and none is connected.
  bool step(core::TimePoint now);

  // Sends error frames and cuts the bus (see above). Takes effect at once.
  void set_bus_off(core::TimePoint now, bool bus_off);
  bool bus_off() const { return bus_off_; }

  EmulatedDrive& drive(std::size_t i) { return drives_[i]; }
  const EmulatedDrive& drive(std::size_t i) const { return drives_[i]; }
  // Frames from the master delivered so far (counted, for tests).
  std::uint64_t frames_from_master() const { return frames_from_master_; }
  // Queues frames a knob produced (EMCY, fault) for sending on the next step.
  Outbox& pending() { return pending_; }
  // The descriptor to wait on (POLLIN) for the master's next frame or connection: the connected master's
  // socket, else the listening socket, else -1. Changes when a master connects or goes.
  int poll_fd() const;
  // Called from step() for every frame the master sent (bus on), with step's `now`; empty: not called.
  // For the rig's latency measurement and logs.
  void set_frame_observer(std::function<void(core::TimePoint, const protocol::CanFrame&)> observer) {
    observer_ = std::move(observer);
  }
  // True while a master is connected. Returns it; never fails.
  bool master_connected() const { return link_ != nullptr; }
  // Masters accepted so far (a restarted service is a new one).
  std::uint64_t masters_accepted() const { return masters_accepted_; }

 private:
  EmulatedDriveBus(int listen_fd, std::unique_ptr<hal::can::CanTransport> link,
                   const EmulatedDriveBusParams& params);
  void flush(core::TimePoint now, Outbox& out);

  int listen_fd_ = -1;
  std::string path_;
  std::unique_ptr<hal::can::CanTransport> link_;
  std::array<EmulatedDrive, 3> drives_;
  core::FixedVector<protocol::CanFrame, 64> pending_;
  bool bus_off_ = false;
  std::uint64_t frames_from_master_ = 0;
  std::uint64_t masters_accepted_ = 0;
  std::function<void(core::TimePoint, const protocol::CanFrame&)> observer_;
};

}  // namespace robogame::rig
