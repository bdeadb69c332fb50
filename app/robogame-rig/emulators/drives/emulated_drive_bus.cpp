#include "app/robogame-rig/emulators/drives/emulated_drive_bus.hpp"

#include <cerrno>
#include <cstring>

#include <linux/can/error.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

namespace robogame::rig {

using protocol::CanFrame;

EmulatedDriveBus::EmulatedDriveBus(int listen_fd, std::unique_ptr<hal::can::CanTransport> link,
                                   const EmulatedDriveBusParams& params)
    : listen_fd_(listen_fd),
      link_(std::move(link)),
      drives_{EmulatedDrive(params.node_ids[0], params.drive),
              EmulatedDrive(params.node_ids[1], params.drive),
              EmulatedDrive(params.node_ids[2], params.drive)} {}

EmulatedDriveBus::~EmulatedDriveBus() {
  if (listen_fd_ >= 0) {
    ::close(listen_fd_);
    ::unlink(path_.c_str());
  }
}

std::unique_ptr<EmulatedDriveBus> EmulatedDriveBus::listen(const std::string& path,
                                                           const EmulatedDriveBusParams& params,
                                                           std::string& error) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof addr.sun_path) {
    error = "emulated CAN bus: socket path '" + path + "' is empty or too long";
    return nullptr;
  }
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    error = std::string("emulated CAN bus: socket: ") + std::strerror(errno);
    return nullptr;
  }
  ::unlink(path.c_str());
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0 || ::listen(fd, 1) != 0) {
    error = "emulated CAN bus: bind/listen on '" + path + "': " + std::strerror(errno);
    ::close(fd);
    return nullptr;
  }
  auto bus = std::unique_ptr<EmulatedDriveBus>(new EmulatedDriveBus(fd, nullptr, params));
  bus->path_ = path;
  return bus;
}

std::unique_ptr<EmulatedDriveBus> EmulatedDriveBus::adopt(int fd, const EmulatedDriveBusParams& params,
                                                          std::string& error) {
  auto link = hal::can::CanTransport::adopt(fd, hal::can::CanParams{}, {}, error);
  if (!link) {
    return nullptr;
  }
  return std::unique_ptr<EmulatedDriveBus>(new EmulatedDriveBus(-1, std::move(link), params));
}

void EmulatedDriveBus::flush(core::TimePoint now, Outbox& out) {
  if (link_ && !bus_off_) {
    for (const CanFrame& f : out) {
      (void)link_->write(now, f);  // a full socket drops the frame, like a congested bus
    }
  }
  out.clear();
}

void EmulatedDriveBus::set_bus_off(core::TimePoint now, bool bus_off) {
  if (bus_off == bus_off_) {
    return;
  }
  struct can_frame err {};
  err.can_id = CAN_ERR_FLAG | (bus_off ? CAN_ERR_BUSOFF : CAN_ERR_RESTARTED);
  err.len = CAN_ERR_DLC;
  if (link_) {
    (void)link_->write_raw(now, err);
  }
  bus_off_ = bus_off;
}

int EmulatedDriveBus::poll_fd() const {
  return link_ ? link_->fd() : listen_fd_;
}

bool EmulatedDriveBus::step(core::TimePoint now) {
  if (!link_ && listen_fd_ >= 0) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd >= 0) {
      std::string error;
      link_ = hal::can::CanTransport::adopt(fd, hal::can::CanParams{}, {}, error);
      if (link_) {
        ++masters_accepted_;
      }
    }
  }
  core::FixedVector<CanFrame, 64> out;
  flush(now, pending_);
  if (link_) {
    core::FixedVector<CanFrame, 64> in;
    const hal::can::IoStatus st = link_->read(now, in);
    if (st == hal::can::IoStatus::kClosed) {
      link_.reset();  // the master went away; wait for the next one
    } else if (!bus_off_) {
      for (const CanFrame& f : in) {
        ++frames_from_master_;
        if (observer_) {
          observer_(now, f);
        }
        for (EmulatedDrive& d : drives_) {
          d.handle(now, f, out);
        }
      }
    }
  }
  for (EmulatedDrive& d : drives_) {
    d.step(now, out);
  }
  flush(now, out);
  return link_ != nullptr || listen_fd_ >= 0;
}

}  // namespace robogame::rig
